// BM_HueMasks: colour codes of one 640x480 stereo pair on one core (target < 1 ms; with the
// fixed gates, and BM_HueMasksAdaptive with the per-frame adapted ones; the *Avx2 variants
// force at most the AVX2 path, as on a CPU without AVX-512, the *Sse2 ones the SSE2 path, as
// on a CPU without AVX2), and
// the original cv::cvtColor(BGR2HSV_FULL) + table loop as the machine-independent baseline.
#include <benchmark/benchmark.h>

#include <opencv2/imgproc.hpp>

#include "bench/bench_scene.h"

namespace stereodock::bench {
namespace {

// The path forced: 2 SSE2 (as on a CPU without AVX2), 1 at most AVX2 (without AVX-512), for
// the ratios in one process; 0 the path Compute chooses (the best the CPU has).
enum Path { kBest = 0, kAvx2 = 1, kSse2 = 2 };
void HueMasks(benchmark::State& state, int path) {
  const BenchScene& s = Scene();
  vision::HueMasker masker(s.marker);
  masker.ForceSse2(path == kSse2);
  masker.ForceAvx2(path == kAvx2);
  vision::StereoCodes codes;
  for (auto _ : state) {
    for (int c = 0; c < 2; ++c) masker.Compute(s.images.image[c], &codes.code[c]);
    benchmark::DoNotOptimize(codes.code[1].data);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());  // stereo pairs
  state.counters["avx2"] = masker.UsesAvx2();
  state.counters["avx512"] = masker.UsesAvx512();
}
void BM_HueMasks(benchmark::State& state) { HueMasks(state, kBest); }
BENCHMARK(BM_HueMasks)->Unit(benchmark::kMicrosecond);
void BM_HueMasksAvx2(benchmark::State& state) { HueMasks(state, kAvx2); }
BENCHMARK(BM_HueMasksAvx2)->Unit(benchmark::kMicrosecond);
void BM_HueMasksSse2(benchmark::State& state) { HueMasks(state, kSse2); }
BENCHMARK(BM_HueMasksSse2)->Unit(benchmark::kMicrosecond);

// The RM-GA's masks (docs/colour.md): statistics of the pair, white balance and adapted
// gates, then both code images, per stereo pair.
void HueMasksAdaptive(benchmark::State& state, int path) {
  const BenchScene& s = Scene();
  vision::HueMasker masker(s.marker, vision::MaskOptions{});
  masker.ForceSse2(path == kSse2);
  masker.ForceAvx2(path == kAvx2);
  vision::StereoCodes codes;
  for (auto _ : state) {
    masker.ComputeStereo(s.images.image[0], s.images.image[1], &codes);
    benchmark::DoNotOptimize(codes.code[1].data);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());  // stereo pairs
  state.counters["avx2"] = masker.UsesAvx2();
  state.counters["avx512"] = masker.UsesAvx512();
}
void BM_HueMasksAdaptive(benchmark::State& state) { HueMasksAdaptive(state, kBest); }
BENCHMARK(BM_HueMasksAdaptive)->Unit(benchmark::kMicrosecond);
void BM_HueMasksAdaptiveAvx2(benchmark::State& state) { HueMasksAdaptive(state, kAvx2); }
BENCHMARK(BM_HueMasksAdaptiveAvx2)->Unit(benchmark::kMicrosecond);
void BM_HueMasksAdaptiveSse2(benchmark::State& state) { HueMasksAdaptive(state, kSse2); }
BENCHMARK(BM_HueMasksAdaptiveSse2)->Unit(benchmark::kMicrosecond);

// The implementation before docs/benchmarks.md's changes: a full HSV image, then a table.
void BM_HueMasksReference(benchmark::State& state) {
  const BenchScene& s = Scene();
  vision::HueMasker masker(s.marker);
  const auto& lut = masker.hue_table();
  const std::uint8_t smin = masker.saturation_min_u8(), vmin = masker.value_min_u8();
  cv::Mat hsv, codes[2];
  for (auto _ : state) {
    for (int c = 0; c < 2; ++c) {
      const cv::Mat& bgr = s.images.image[c];
      cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV_FULL);
      codes[c].create(bgr.size(), CV_8UC1);
      for (int y = 0; y < bgr.rows; ++y) {
        const std::uint8_t* p = hsv.ptr<std::uint8_t>(y);
        std::uint8_t* out = codes[c].ptr<std::uint8_t>(y);
        for (int x = 0; x < bgr.cols; ++x) {
          const bool gate = p[3 * x + 1] >= smin && p[3 * x + 2] >= vmin;
          out[x] = gate ? lut[p[3 * x]] : 0;
        }
      }
    }
    benchmark::DoNotOptimize(codes[1].data);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_HueMasksReference)->Unit(benchmark::kMicrosecond);

// cv::cvtColor alone on both images: what the OpenCV conversion costs on this machine.
void BM_CvtColorHsvFull(benchmark::State& state) {
  const BenchScene& s = Scene();
  cv::Mat hsv[2];
  for (auto _ : state) {
    for (int c = 0; c < 2; ++c) cv::cvtColor(s.images.image[c], hsv[c], cv::COLOR_BGR2HSV_FULL);
    benchmark::DoNotOptimize(hsv[1].data);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_CvtColorHsvFull)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace stereodock::bench
