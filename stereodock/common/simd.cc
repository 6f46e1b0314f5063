// The SIMD layer's targets and its one switch (common/simd.h): the Highway target behind each
// Target, and Highway's test hook (hwy::SetSupportedTargetsForTest) as the switch, so that
// HWY_DYNAMIC_DISPATCH in every kernel file picks the forced target.
#include "stereodock/common/simd.h"

#include <atomic>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <string>

#include "stereodock/common/simd_targets.h"
#include <hwy/highway.h>
#include <hwy/targets.h>

#include "stereodock/common/check.h"

namespace stereodock::simd {
namespace {

constexpr Target kAllTargets[] = {Target::kAvx512, Target::kAvx2, Target::kSse4, Target::kSsse3,
                                  Target::kNeon,   Target::kScalar};

// Highway's bit of a target; 0 for kScalar (no Highway).
std::int64_t HighwayBit(Target t) {
  switch (t) {
    case Target::kScalar: return 0;
    case Target::kSsse3: return HWY_SSSE3;
    case Target::kSse4: return HWY_SSE4;
    case Target::kAvx2: return HWY_AVX2;
    case Target::kAvx512: return HWY_AVX3;
    case Target::kNeon: return HWY_NEON;
  }
  return 0;
}

// Whether SetTarget chose the active target (internal::active_target).
std::atomic<bool> forced{false};

void Apply(Target t) {
  // The mock mask holds the one target; 0 lifts it. Highway re-chooses at the next dispatch.
  hwy::SetSupportedTargetsForTest(t == Target::kScalar ? 0 : HighwayBit(t));
  internal::active_target.store(static_cast<int>(t));
}

// The target without SetTarget: STEREODOCK_SIMD's if it names an available one, else the best.
Target DefaultTarget() {
  static const Target chosen = [] {
    const Target best = AvailableTargets().front();
    const char* env = std::getenv("STEREODOCK_SIMD");
    if (env == nullptr || *env == '\0') return best;
    Target t;
    if (ParseTarget(env, &t) && IsAvailable(t)) return t;
    std::string names;
    for (const Target a : AvailableTargets()) names += std::string(" ") + TargetName(a);
    std::fprintf(stderr, "STEREODOCK_SIMD=%s: not a target this build and CPU run (%s ); using %s\n", env,
                 names.c_str(), TargetName(best));
    return best;
  }();
  return chosen;
}

std::once_flag default_applied;

}  // namespace

const char* TargetName(Target t) {
  switch (t) {
    case Target::kScalar: return "scalar";
    case Target::kSsse3: return "ssse3";
    case Target::kSse4: return "sse4";
    case Target::kAvx2: return "avx2";
    case Target::kAvx512: return "avx512";
    case Target::kNeon: return "neon";
  }
  return "unknown";
}

bool ParseTarget(std::string_view name, Target* t) {
  for (const Target c : kAllTargets) {
    if (name == TargetName(c)) {
      *t = c;
      return true;
    }
  }
  return false;
}

const std::vector<Target>& AvailableTargets() {
  static const std::vector<Target> targets = [] {
    // What the CPU runs, asked before any mock: the switch has not been used yet, since it
    // needs this list first.
    const std::int64_t runs = hwy::SupportedTargets() & HWY_TARGETS;
    std::vector<Target> v;
    for (const Target t : kAllTargets)
      if (t == Target::kScalar || (runs & HighwayBit(t)) != 0) v.push_back(t);
    return v;
  }();
  return targets;
}

bool IsAvailable(Target t) {
  for (const Target a : AvailableTargets())
    if (a == t) return true;
  return false;
}

namespace internal {
std::atomic<int> active_target{-1};

Target InitActiveTarget() {
  std::call_once(default_applied, [] {
    if (active_target.load() < 0) Apply(DefaultTarget());
  });
  return static_cast<Target>(active_target.load());
}
}  // namespace internal

void SetTarget(Target t) {
  STEREODOCK_CHECK_MSG(IsAvailable(t), "SIMD target " << TargetName(t) << " is not available on this CPU");
  internal::InitActiveTarget();  // the default is applied once, before any forcing
  Apply(t);
  forced.store(true);
}

void ResetTarget() {
  internal::InitActiveTarget();
  Apply(DefaultTarget());
  forced.store(false);
}

bool TargetIsForced() { return forced.load(); }

ScopedTarget::ScopedTarget(Target t) : previous_(ActiveTarget()), previous_forced_(TargetIsForced()) {
  SetTarget(t);
}

ScopedTarget::~ScopedTarget() {
  if (previous_forced_) {
    SetTarget(previous_);
  } else {
    ResetTarget();
  }
}

}  // namespace stereodock::simd
