// Benchmarks on every SIMD target (common/simd.h): the argument list of one benchmark per
// target this build and CPU have, and the scope that forces it (docs/simd.md).
#pragma once

#include <benchmark/benchmark.h>

#include "stereodock/common/simd.h"

namespace stereodock::bench {

/// One benchmark argument per available target (its index in simd::AvailableTargets()).
inline void EverySimdTarget(benchmark::internal::Benchmark* b) {
  for (std::size_t i = 0; i < simd::AvailableTargets().size(); ++i) b->Arg(static_cast<int>(i));
}

/// The target of a benchmark's argument, forced for the benchmark's lifetime, and named in
/// its label.
class BenchTarget {
 public:
  explicit BenchTarget(benchmark::State& state)
      : scoped_(simd::AvailableTargets().at(static_cast<std::size_t>(state.range(0)))) {
    state.SetLabel(simd::TargetName(simd::ActiveTarget()));
  }

 private:
  simd::ScopedTarget scoped_;
};

}  // namespace stereodock::bench
