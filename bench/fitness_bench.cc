// BM_FitnessEval: one candidate scored on both images, near the true pose (arg 0, the
// tracking case) and over random candidates of the search space (arg 1, the re-seeded
// part of every generation). BM_FitnessEvalReference runs the obvious double-precision
// implementation on the same candidates so that the ratio is machine-independent. Argument
// `rig` (bench/bench_scene.h): on a distorted rig BM_FitnessEval scores as the RM-GA does,
// through the ideal rig on the remapped codes (docs/fitness.md §2a), and the reference goes
// through the lens model on the cameras' own codes (what every candidate cost before).
#include <benchmark/benchmark.h>

#include <random>
#include <string>
#include <vector>

#include "bench/bench_scene.h"
#include "stereodock/estimation/fitness.h"
#include "stereodock/estimation/ideal_view.h"
#include "stereodock/estimation/search_space.h"

namespace stereodock::bench {
namespace {

/// 256 fixed-seed candidates: near the truth (±5 mm, ±0.01 in ε) or uniform in the space.
std::vector<geometry::Isometry3> Candidates(bool random) {
  const BenchScene& s = Scene();  // the same candidates on every rig
  std::mt19937_64 rng(random ? 11 : 7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const estimation::SearchSpace space;
  const optim::SearchBox box = space.Box();
  const geometry::PoseParams truth = geometry::FromIsometry(s.H_T_M_true);
  std::vector<geometry::Isometry3> out;
  for (int k = 0; k < 256; ++k) {
    double p[6];
    for (int d = 0; d < 6; ++d) {
      if (random) {
        p[d] = box.lower[d] + (box.upper[d] - box.lower[d]) * 0.5 * (u(rng) + 1.0);
      } else {
        const double centre = d < 3 ? truth.position_m[d] : truth.epsilon[d - 3];
        p[d] = centre + (d < 3 ? 0.005 : 0.01) * u(rng);
      }
    }
    out.push_back(space.ToPose(p));
  }
  return out;
}

template <bool kReference>
void FitnessEval(benchmark::State& state) {
  const BenchRig rig = static_cast<BenchRig>(state.range(1));
  const BenchScene& s = Scene(rig);
  const estimation::IdealView view(s.rig, estimation::IdealViewOptions{});
  const estimation::FitnessFunction exact(s.rig, s.marker, estimation::FitnessOptions{});
  const estimation::FitnessFunction ideal(view.rig(), s.marker, estimation::FitnessOptions{});
  vision::StereoCodes ideal_codes = s.codes;
  if (view.active()) view.Remap(s.codes, &ideal_codes);
  const auto poses = Candidates(state.range(0) != 0);
  std::size_t k = 0;
  double sum = 0.0;
  for (auto _ : state) {
    const auto& T = poses[k++ & 255];
    if constexpr (kReference) {
      sum += estimation::internal::EvaluateReference(exact, s.codes, T);
    } else {
      sum += ideal.Evaluate(ideal_codes, T);
    }
  }
  benchmark::DoNotOptimize(sum);
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(std::string(state.range(0) ? "random, " : "near, ") + BenchRigName(rig));
}

void BM_FitnessEval(benchmark::State& state) { FitnessEval<false>(state); }
void BM_FitnessEvalReference(benchmark::State& state) { FitnessEval<true>(state); }
BENCHMARK(BM_FitnessEval)->ArgNames({"", "rig"})->ArgsProduct({{0, 1}, {0, 1, 2, 3}})->Unit(benchmark::kNanosecond);
BENCHMARK(BM_FitnessEvalReference)->ArgNames({"", "rig"})->ArgsProduct({{0, 1}, {0, 1, 2, 3}})
    ->Unit(benchmark::kNanosecond);

}  // namespace
}  // namespace stereodock::bench
