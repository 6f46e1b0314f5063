// Brackets for the AVX-512 kernels (internal): GCC 12's AVX-512 intrinsics start from
// _mm512_undefined_*(), a self-initialised variable that -Wuninitialized and
// -Wmaybe-uninitialized report wherever they are inlined (GCC bug 105593, fixed in GCC 13).
// A file's AVX-512 kernels sit between STEREODOCK_AVX512_KERNELS_BEGIN and
// STEREODOCK_AVX512_KERNELS_END, which turn the two warnings off there and only there: the
// one place the workaround is written (vision/hue_masks.cc, render/upsample.cc and the
// benchmark of the frame guard's former intrinsics use it; Highway's AVX-512 code, common/simd.h,
// needs none).
#pragma once

#define STEREODOCK_PRAGMA_PUSH_UNINITIALIZED_ \
  _Pragma("GCC diagnostic push") _Pragma("GCC diagnostic ignored \"-Wuninitialized\"")
#if defined(__clang__)
#define STEREODOCK_AVX512_KERNELS_BEGIN STEREODOCK_PRAGMA_PUSH_UNINITIALIZED_
#else
#define STEREODOCK_AVX512_KERNELS_BEGIN \
  STEREODOCK_PRAGMA_PUSH_UNINITIALIZED_ _Pragma("GCC diagnostic ignored \"-Wmaybe-uninitialized\"")
#endif
#define STEREODOCK_AVX512_KERNELS_END _Pragma("GCC diagnostic pop")
