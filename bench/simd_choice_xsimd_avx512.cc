// The decision prototype's xsimd kernel for xsimd::avx512bw (docs/simd.md), in a file of its own
// compiled with that architecture's flags (bench/CMakeLists.txt).
#include "stereodock/common/avx512_kernels.h"
#define STEREODOCK_XSIMD_KERNEL
STEREODOCK_AVX512_KERNELS_BEGIN  // GCC 12 bug 105593, in xsimd's AVX-512 code too
#include "bench/simd_choice_xsimd.h"

namespace stereodock::bench {

DigestRowFn XsimdDigestRowAvx512() {
#if defined(__AVX512BW__) && defined(__AVX512DQ__)
  return &XsimdDigestRow<xsimd::avx512bw>;
#else
  return nullptr;
#endif
}

}  // namespace stereodock::bench
STEREODOCK_AVX512_KERNELS_END
