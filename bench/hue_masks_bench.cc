// BM_HueMasks: colour codes of one 640x480 stereo pair on one core (target < 1 ms) with the
// fixed gates, on every SIMD target (common/simd.h; argument: the target's index, named in
// the label), and BM_HueMasksAdaptive with the per-frame adapted ones (statistics, white
// balance, both code images). Beside them the hand-written SSE2 / AVX2 / AVX-512 kernels
// the Highway kernel replaced (bench/hue_masks_intrinsics.h; *Intrinsics, argument 0
// AVX-512, 1 AVX2, 2 SSE2), which must give the same codes, until docs/simd.md's comparison
// is accepted; and the original cv::cvtColor(BGR2HSV_FULL) + table loop as the
// machine-independent baseline.
#include <benchmark/benchmark.h>

#include <opencv2/imgproc.hpp>

#include "bench/bench_scene.h"
#include "bench/hue_masks_intrinsics.h"
#include "bench/simd_bench_util.h"

namespace stereodock::bench {
namespace {

void BM_HueMasks(benchmark::State& state) {
  const BenchTarget target(state);
  const BenchScene& s = Scene();
  vision::HueMasker masker(s.marker);
  vision::StereoCodes codes;
  for (auto _ : state) {
    for (int c = 0; c < 2; ++c) masker.Compute(s.images.image[c], &codes.code[c]);
    benchmark::DoNotOptimize(codes.code[1].data);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());  // stereo pairs
}
BENCHMARK(BM_HueMasks)->ArgName("target")->Apply(EverySimdTarget)->Unit(benchmark::kMicrosecond);

// The RM-GA's masks (docs/colour.md): statistics of the pair, white balance and adapted
// gates, then both code images, per stereo pair.
void BM_HueMasksAdaptive(benchmark::State& state) {
  const BenchTarget target(state);
  const BenchScene& s = Scene();
  vision::HueMasker masker(s.marker, vision::MaskOptions{});
  vision::StereoCodes codes;
  for (auto _ : state) {
    masker.ComputeStereo(s.images.image[0], s.images.image[1], &codes);
    benchmark::DoNotOptimize(codes.code[1].data);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());  // stereo pairs
}
BENCHMARK(BM_HueMasksAdaptive)->ArgName("target")->Apply(EverySimdTarget)->Unit(benchmark::kMicrosecond);

#if defined(__x86_64__) && defined(__GNUC__)
// The old kernels on `path` (0 AVX-512, 1 AVX2, 2 SSE2), after checking that they give the
// Highway kernel's codes; with `adaptive`, Adapt (the same code for both) then both images.
void HueMasksIntrinsics(benchmark::State& state, bool adaptive) {
  const int path = static_cast<int>(state.range(0));
  if (!hue_intrinsics::PathAvailable(path)) {
    state.SkipWithError("the CPU lacks this path's instructions");
    return;
  }
  const BenchScene& s = Scene();
  vision::HueMasker masker(s.marker, vision::MaskOptions{});
  if (adaptive) masker.Adapt(s.images.image, 2);
  vision::StereoCodes want, codes;
  for (int c = 0; c < 2; ++c) {
    masker.Compute(s.images.image[c], &want.code[c]);
    hue_intrinsics::Compute(masker.kernel_params(), path, s.images.image[c], &codes.code[c]);
    if (cv::countNonZero(want.code[c] != codes.code[c]) != 0) {
      state.SkipWithError("the intrinsics give other codes");
      return;
    }
  }
  for (auto _ : state) {
    if (adaptive) masker.Adapt(s.images.image, 2);
    for (int c = 0; c < 2; ++c) hue_intrinsics::Compute(masker.kernel_params(), path, s.images.image[c], &codes.code[c]);
    benchmark::DoNotOptimize(codes.code[1].data);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(hue_intrinsics::PathName(path));
}
void BM_HueMasksIntrinsics(benchmark::State& state) { HueMasksIntrinsics(state, false); }
BENCHMARK(BM_HueMasksIntrinsics)->ArgName("path")->DenseRange(0, 2)->Unit(benchmark::kMicrosecond);
void BM_HueMasksAdaptiveIntrinsics(benchmark::State& state) { HueMasksIntrinsics(state, true); }
BENCHMARK(BM_HueMasksAdaptiveIntrinsics)->ArgName("path")->DenseRange(0, 2)->Unit(benchmark::kMicrosecond);
#endif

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
