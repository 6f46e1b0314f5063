// The RM-GA on the real fitness: one generation of 60 (threads 1 and 2), one 33 ms frame
// of PoseEstimator::ProcessFrame (refinement off and on), the refinement alone and a 2 mm
// y-z full-search landscape, on the pinhole rig and (argument `rig`, bench/bench_scene.h) on
// three distorted rigs, whose candidates are scored on ideal views (docs/fitness.md §2a);
// BM_IdealViewRemap is that per-frame remap alone. All seeds fixed; the GA is warmed up so
// that its population tracks the marker, the state it spends its frames in.
#include <array>
#include <benchmark/benchmark.h>

#include <chrono>
#include <string>

#include "bench/bench_scene.h"
#include "stereodock/estimation/ideal_view.h"
#include "stereodock/estimation/pose_estimator.h"
#include "stereodock/estimation/refine.h"
#include "stereodock/optim/full_search.h"
#include "stereodock/optim/rmga.h"

namespace stereodock::bench {
namespace {

estimation::PoseEstimator MakeEstimator(int threads, bool refine, BenchRig rig = BenchRig::kPinhole) {
  const BenchScene& s = Scene(rig);
  estimation::EstimatorOptions eo;
  eo.threads = threads;
  eo.refine_enabled = refine;
  estimation::PoseEstimator est(s.rig, s.marker, eo, /*seed=*/1);
  // Warm-up: a few frames so that the population has converged on the marker.
  for (int f = 0; f < 5; ++f)
    est.ProcessFrame(s.images.image[0], s.images.image[1],
                     estimation::FrameBudget::Generations(50));
  return est;
}

// Each iteration runs one RM-GA Step of kGenerations generations on the same frame; its
// initial rescoring of the carried population (60 evaluations) is counted as one more
// generation, so the per-generation figures are slightly conservative.
void BM_RmgaGeneration(benchmark::State& state) {
  constexpr int kGenerations = 50;
  const int threads = static_cast<int>(state.range(0));
  const BenchRig rig = static_cast<BenchRig>(state.range(1));
  const estimation::PoseEstimator est = MakeEstimator(threads, false, rig);
  optim::Rmga ga(est.options().space.Box(), est.options().ga, /*seed=*/3);
  const optim::BatchObjective objective = [&est](const double* p, int n, double* f) {
    est.EvaluateCandidates(p, n, f);
  };
  optim::StopRule stop;
  stop.max_generations = kGenerations;
  for (int w = 0; w < 4; ++w) ga.Step(objective, stop);
  long evaluations = 0, generations = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (auto _ : state) {
    const optim::RmgaSummary r = ga.Step(objective, stop);
    evaluations += r.evaluations;
    generations += r.generations + 1;
    benchmark::DoNotOptimize(r.best_fitness);
  }
  const double elapsed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double per_33ms = 0.033 * generations / elapsed_s;
  state.SetItemsProcessed(evaluations);
  state.counters["generations_per_33ms"] = per_33ms;
  state.counters["x_paper"] = per_33ms / kPaperGenerationsPer33ms;
  state.counters["us_per_generation"] = 1e6 * elapsed_s / generations;
  state.SetLabel(BenchRigName(rig));
}
BENCHMARK(BM_RmgaGeneration)->ArgNames({"threads", "rig"})->ArgsProduct({{1, 2}, {0, 1, 2, 3}})->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// One whole 33 ms frame (masks + GA until the deadline [+ refinement]).
// Counters: generations per frame, mask_ms (colour codes and, on a distorted rig, the remap
// into the ideal views), remap_ms (the remap alone), refine_ms, ideal_view (1: scored on them).
void BM_RmgaFrame(benchmark::State& state) {
  const bool refine = state.range(0) != 0;
  const BenchRig rig = static_cast<BenchRig>(state.range(1));
  const BenchScene& s = Scene(rig);
  estimation::PoseEstimator est = MakeEstimator(1, refine, rig);
  long generations = 0, frames = 0, ideal = 0;
  double mask_s = 0.0, remap_s = 0.0, refine_s = 0.0;
  for (auto _ : state) {
    const estimation::FrameEstimate r = est.ProcessFrame(
        s.images.image[0], s.images.image[1], estimation::FrameBudget::Seconds(0.033));
    generations += r.generations;
    mask_s += r.mask_s;
    remap_s += r.remap_s;
    refine_s += r.refine_s;
    ideal += r.ideal_view;
    ++frames;
  }
  state.counters["generations"] = static_cast<double>(generations) / frames;
  state.counters["x_paper"] = static_cast<double>(generations) / frames / kPaperGenerationsPer33ms;
  state.counters["mask_ms"] = 1e3 * mask_s / frames;
  state.counters["remap_ms"] = 1e3 * remap_s / frames;
  state.counters["refine_ms"] = 1e3 * refine_s / frames;
  state.counters["ideal_view"] = static_cast<double>(ideal) / frames;
  state.SetLabel(std::string(refine ? "refine on, " : "refine off, ") + BenchRigName(rig));
}
BENCHMARK(BM_RmgaFrame)->ArgNames({"refine", "rig"})->ArgsProduct({{0, 1}, {0, 1, 2, 3}})->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// The per-frame remap of both cameras' codes into their ideal views (a distorted rig's only
// extra work per frame before the GA). Counter: ideal_px, the pixels of one ideal view.
void BM_IdealViewRemap(benchmark::State& state) {
  const BenchRig rig = static_cast<BenchRig>(state.range(0));
  const BenchScene& s = Scene(rig);
  const estimation::IdealView view(s.rig, estimation::IdealViewOptions{});
  vision::StereoCodes ideal;
  for (auto _ : state) {
    view.Remap(s.codes, &ideal);
    benchmark::DoNotOptimize(ideal.code[0].data);
  }
  state.counters["ideal_px"] = static_cast<double>(view.rig().width()) * view.rig().height();
  state.SetLabel(BenchRigName(rig));
}
BENCHMARK(BM_IdealViewRemap)->ArgName("rig")->Arg(1)->Arg(2)->Arg(3)->Unit(benchmark::kMicrosecond);

// The refinement alone, from the GA's typical start: the true pose off by a few mm. On a
// distorted rig as the estimator runs it: scores on the ideal views, edges on the cameras'
// own codes through the lens model.
void BM_Refine(benchmark::State& state) {
  const BenchRig rig = static_cast<BenchRig>(state.range(0));
  const BenchScene& s = Scene(rig);
  const estimation::IdealView view(s.rig, estimation::IdealViewOptions{});
  const estimation::FitnessFunction fitness(view.rig(), s.marker, estimation::FitnessOptions{});
  vision::StereoCodes ideal = s.codes;
  if (view.active()) view.Remap(s.codes, &ideal);
  geometry::Isometry3 start = s.H_T_M_true;
  start.translation() += geometry::Vec3(0.006, -0.003, 0.002);
  const estimation::RefineOptions options;
  bool ok = true;
  for (auto _ : state) {
    const estimation::RefineResult r =
        estimation::RefinePose(fitness, ideal, s.rig, s.codes, start, options, /*yaw_only=*/false);
    ok &= r.ok;
    benchmark::DoNotOptimize(r.H_T_M);
  }
  if (!ok) state.SkipWithError("refinement failed");
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(BenchRigName(rig));
}
BENCHMARK(BM_Refine)->ArgName("rig")->Arg(0)->Arg(1)->Arg(2)->Arg(3)->Unit(benchmark::kMicrosecond);

// The refinement as the estimator runs it, with the camera images (the colour edges), pinhole
// rig: local_passes 0 is the half-way point between the profile's outer quarters alone (before
// the local plateaus), 2 the default (RefineOptions::colour_edge_local_passes). Old against
// new in one run.
void BM_RefineColourEdges(benchmark::State& state) {
  const BenchScene& s = Scene(BenchRig::kPinhole);
  const estimation::FitnessFunction fitness(s.rig, s.marker, estimation::FitnessOptions{});
  geometry::Isometry3 start = s.H_T_M_true;
  start.translation() += geometry::Vec3(0.006, -0.003, 0.002);
  estimation::RefineOptions options;
  options.colour_edge_local_passes = static_cast<int>(state.range(0));
  const std::array<cv::Mat, 2> images{s.images.image[0], s.images.image[1]};
  bool ok = true;
  for (auto _ : state) {
    const estimation::RefineResult r =
        estimation::RefinePose(fitness, s.codes, s.rig, s.codes, start, options, /*yaw_only=*/false, &images);
    ok &= r.ok;
    benchmark::DoNotOptimize(r.H_T_M);
  }
  if (!ok) state.SkipWithError("refinement failed");
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_RefineColourEdges)->ArgName("local_passes")->Arg(0)->Arg(2)->Unit(benchmark::kMicrosecond);

// The refinement with one sphere wholly hidden (its bit cleared in both code images): the
// hidden sphere's local search and failed edge fit, then the partial pose from the other
// two (docs/occlusion.md). Argument: the hidden sphere.
void BM_RefineOneSphereHidden(benchmark::State& state) {
  const BenchScene& s = Scene();
  const estimation::FitnessFunction fitness(s.rig, s.marker, estimation::FitnessOptions{});
  const int hidden = static_cast<int>(state.range(0));
  vision::StereoCodes codes;
  for (int c = 0; c < 2; ++c) {
    codes.code[c] = s.codes.code[c].clone();
    codes.code[c] &= cv::Scalar(static_cast<double>(0xFFu & ~(1u << hidden)));
  }
  geometry::Isometry3 start = s.H_T_M_true;
  start.translation() += geometry::Vec3(0.006, -0.003, 0.002);
  const estimation::RefineOptions options;
  bool ok = true;
  for (auto _ : state) {
    const estimation::RefineResult r =
        estimation::RefinePose(fitness, codes, start, options, /*yaw_only=*/false);
    ok &= r.ok && r.missing == hidden;
    benchmark::DoNotOptimize(r.H_T_M);
  }
  if (!ok) state.SkipWithError("no partial pose");
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_RefineOneSphereHidden)->ArgName("hidden")->Arg(0)->Arg(2)->Unit(benchmark::kMicrosecond);

// Fitness landscape over y and z (±50 mm at 2 mm, 51 x 51 poses) with x and ε at truth, on
// 1 or 2 threads: one batch of 2601 candidates amortises the OpenMP fork/join that
// dominates a 60-candidate generation, so this shows how the fitness itself scales.
void BM_FullSearchYZ(benchmark::State& state) {
  const BenchScene& s = Scene();
  const estimation::PoseEstimator est = MakeEstimator(static_cast<int>(state.range(0)), false);
  const auto truth = est.options().space.FromPose(s.H_T_M_true);
  optim::SearchBox box;
  box.lower = truth;
  box.upper = truth;
  box.lower[1] -= 0.05, box.upper[1] += 0.05;
  box.lower[2] -= 0.05, box.upper[2] += 0.05;
  optim::FullSearchOptions fo;
  fo.counts = {1, 51, 51, 1, 1, 1};
  fo.batch = 51 * 51;
  const optim::BatchObjective objective = [&est](const double* p, int n, double* f) {
    est.EvaluateCandidates(p, n, f);
  };
  long evaluations = 0;
  for (auto _ : state) {
    const optim::FullSearchResult r = optim::FullSearch(box, fo, objective);
    evaluations += r.evaluations;
    benchmark::DoNotOptimize(r.best_fitness);
  }
  state.SetItemsProcessed(evaluations);
}
BENCHMARK(BM_FullSearchYZ)->ArgName("threads")->Arg(1)->Arg(2)->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace stereodock::bench
