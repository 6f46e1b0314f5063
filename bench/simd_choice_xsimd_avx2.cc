// The decision prototype's xsimd kernel for xsimd::avx2 (docs/simd.md), in a file of its own
// compiled with that architecture's flags (bench/CMakeLists.txt).
#define STEREODOCK_XSIMD_KERNEL
#include "bench/simd_choice_xsimd.h"

namespace stereodock::bench {

DigestRowFn XsimdDigestRowAvx2() {
#if defined(__AVX2__)
  return &XsimdDigestRow<xsimd::avx2>;
#else
  return nullptr;
#endif
}

}  // namespace stereodock::bench
