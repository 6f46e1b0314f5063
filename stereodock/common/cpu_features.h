// What the CPU can run, asked once per process (internal): the hand-written SIMD kernels of the
// renderer, the colour masks and the fitness are chosen at run time with these, so one build
// runs everywhere and every path gives the same bytes (docs/benchmarks.md). Kernels ported to
// the SIMD layer ask common/simd.h instead (docs/simd.md).
#pragma once

namespace stereodock::internal {

/// AVX2 (x86-64 with GCC or clang); false elsewhere.
inline bool CpuHasAvx2() {
#if defined(__x86_64__) && defined(__GNUC__)
  static const bool yes = __builtin_cpu_supports("avx2");
  return yes;
#else
  return false;
#endif
}

/// AVX-512 F, BW and DQ (what the AVX-512 kernels use); false elsewhere.
inline bool CpuHasAvx512() {
#if defined(__x86_64__) && defined(__GNUC__)
  static const bool yes = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
                          __builtin_cpu_supports("avx512dq");
  return yes;
#else
  return false;
#endif
}

}  // namespace stereodock::internal
