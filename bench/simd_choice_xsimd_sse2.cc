// The decision prototype's xsimd kernel for xsimd::sse2 (docs/simd.md), in a file of its own
// compiled with that architecture's flags (bench/CMakeLists.txt).
#define STEREODOCK_XSIMD_KERNEL
#include "bench/simd_choice_xsimd.h"

namespace stereodock::bench {

DigestRowFn XsimdDigestRowSse2() {
#if defined(__SSE2__)
  return &XsimdDigestRow<xsimd::sse2>;
#else
  return nullptr;
#endif
}

}  // namespace stereodock::bench
