// BM_FrameGuard: the frame guard's check of one 640x480 stereo pair (content hash for freeze
// detection + mean for black detection), against the first implementation in the same run
// (serial FNV-1a chain, then cv::mean). Figures in docs/benchmarks.md.
#include <cstring>

#include <benchmark/benchmark.h>

#include "bench/bench_scene.h"
#include "stereodock/estimation/frame_guard.h"

namespace stereodock::bench {
namespace {

void BM_FrameGuardCheck(benchmark::State& state) {
  const BenchScene& s = Scene();
  estimation::FrameGuard guard;
  double t = 0.0;
  for (auto _ : state) {
    // The same pair every time would be "frozen" after the first; the check does the same
    // work either way.
    benchmark::DoNotOptimize(guard.Check(s.images.image[0], s.images.image[1], t += 1.0 / 30.0));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_FrameGuardCheck)->Unit(benchmark::kMicrosecond);

std::uint64_t SerialFnv(const cv::Mat& image) {
  std::uint64_t h = 1469598103934665603ull;
  const std::size_t row_bytes = image.cols * image.elemSize();
  for (int y = 0; y < image.rows; ++y) {
    const unsigned char* p = image.ptr<unsigned char>(y);
    for (std::size_t i = 0; i + 8 <= row_bytes; i += 8) {
      std::uint64_t w;
      std::memcpy(&w, p + i, 8);
      h = (h ^ w) * 1099511628211ull;
    }
  }
  return h;
}

void BM_FrameGuardReference(benchmark::State& state) {
  const BenchScene& s = Scene();
  for (auto _ : state) {
    for (int c = 0; c < 2; ++c) {
      benchmark::DoNotOptimize(SerialFnv(s.images.image[c]));
      benchmark::DoNotOptimize(cv::mean(s.images.image[c]));
    }
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_FrameGuardReference)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace stereodock::bench
