// The Highway targets stereodock's kernels are compiled for (docs/simd.md), included by every
// kernel file before Highway's own headers so that each file, and common/simd.cc's list of
// targets, sees the same set. Left out: AVX3_DL (Ice Lake's extensions; the kernels gain
// nothing from them over AVX3) and the SVE targets, whose vectors have no compile-time length
// (the kernels keep fixed-width lane arrays; the ARM boards vehicles carry, a Raspberry Pi 4's
// Cortex-A72 and the Jetsons' Carmel and Cortex-A78AE, have NEON and no SVE).
#pragma once

#if defined(HWY_DISABLED_TARGETS)
#error "stereodock/common/simd_targets.h must come before any Highway header"
#endif
#define HWY_DISABLED_TARGETS (HWY_AVX3_DL | HWY_SVE | HWY_SVE2 | HWY_SVE_256 | HWY_SVE2_128)
