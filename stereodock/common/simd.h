// One SIMD layer (docs/simd.md): the instruction sets stereodock's kernels are written for,
// which of them this build compiled and this CPU runs, and the one process-wide switch that
// forces one of them for tests and benchmarks (SetTarget, or the environment variable
// STEREODOCK_SIMD=scalar|ssse3|sse4|avx2|avx512|neon). A kernel is written once with
// Highway (hwy/foreach_target.h) beside its plain C++ reference; it asks ActiveTarget() once
// per call and runs the reference for Target::kScalar, else Highway's dynamic dispatch, which
// this switch narrows to the chosen target. Every target gives the same bytes
// (tests/common/simd_equivalence_test.cc).
#pragma once

#include <atomic>
#include <string_view>
#include <vector>

namespace stereodock::simd {

enum class Target {
  kScalar,  ///< the kernels' plain C++ references; also what Highway's fallback target
            ///< (HWY_SCALAR or HWY_EMU128: x86-64 CPUs without SSSE3) runs
  kSsse3,   ///< Highway's lowest x86 SIMD target
  kSse4,    ///< SSE4.2 (+ CLMUL, AES)
  kAvx2,    ///< AVX2 (+ BMI2, FMA, F16C; the kernels contract no multiply-add)
  kAvx512,  ///< Highway's AVX3: AVX-512 F, VL, DQ, BW
  kNeon,    ///< AArch64 NEON (Advanced SIMD)
};

/// "scalar", "ssse3", "sse4", "avx2", "avx512", "neon".
const char* TargetName(Target t);
/// The target of a name above; false for any other name.
bool ParseTarget(std::string_view name, Target* t);

/// The targets this build has kernels for and this CPU runs, best first; kScalar is always
/// there, last.
const std::vector<Target>& AvailableTargets();
bool IsAvailable(Target t);

namespace internal {
/// The active target as an int, -1 before the first ActiveTarget().
extern std::atomic<int> active_target;
Target InitActiveTarget();
}  // namespace internal

/// The target the kernels run: the one SetTarget forced, else the one STEREODOCK_SIMD names
/// (read at the first call; a name that is not an available target is reported once on
/// stderr and ignored), else the best available. One relaxed atomic load after the first
/// call (kernels ask once per call).
inline Target ActiveTarget() {
  const int t = internal::active_target.load(std::memory_order_relaxed);
  return t >= 0 ? static_cast<Target>(t) : internal::InitActiveTarget();
}

/// Forces `t` for every kernel of the process (tests and benchmarks; not while kernels run
/// on other threads). Throws InvariantError when `t` is not available.
void SetTarget(Target t);
/// Back to STEREODOCK_SIMD's choice, or the best available.
void ResetTarget();
/// Whether SetTarget forced the active target (not STEREODOCK_SIMD or the default).
bool TargetIsForced();

/// SetTarget for a scope, then back to the target before it.
class ScopedTarget {
 public:
  explicit ScopedTarget(Target t);
  ~ScopedTarget();
  ScopedTarget(const ScopedTarget&) = delete;
  ScopedTarget& operator=(const ScopedTarget&) = delete;

 private:
  Target previous_;
  bool previous_forced_;
};

}  // namespace stereodock::simd
