// The classical baseline's frame (docs/baseline.md): BlobEstimator::ProcessFrame on the
// shared benchmark pair (bench_scene.h), whole frame and its parts, comparable with
// BM_RmgaFrame (bench/estimator_bench.cc). Stateless estimator: no warm-up needed.
#include <benchmark/benchmark.h>

#include "bench/bench_scene.h"
#include "stereodock/estimation/blob_estimator.h"

namespace stereodock::bench {
namespace {

// One whole frame (masks + blobs + triangulation + fit + the model fitness at the pose).
// Arg: the centre method (0 auto, the default; 1 moments; 2 enclosing circle).
void BM_BlobEstimatorFrame(benchmark::State& state) {
  const BenchScene& s = Scene();
  estimation::BlobEstimatorOptions o;
  const estimation::BlobCentre centres[3] = {estimation::BlobCentre::kAuto,
                                             estimation::BlobCentre::kMoments,
                                             estimation::BlobCentre::kEnclosingCircle};
  o.centre = centres[state.range(0)];
  estimation::BlobEstimator est(s.rig, s.marker, o);
  long frames = 0, detected = 0;
  double mask_s = 0.0;
  for (auto _ : state) {
    const estimation::FrameEstimate r = est.ProcessFrame(s.images.image[0], s.images.image[1]);
    mask_s += r.mask_s;
    detected += r.detected;
    ++frames;
    benchmark::DoNotOptimize(r.H_T_M);
  }
  state.counters["mask_ms"] = 1e3 * mask_s / frames;
  state.counters["detected"] = static_cast<double>(detected) / frames;
  state.SetLabel(estimation::BlobCentreName(o.centre));
}
BENCHMARK(BM_BlobEstimatorFrame)->ArgName("centre")->Arg(0)->Arg(1)->Arg(2)->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace stereodock::bench
