// BM_UpsampleWiden and BM_UpsampleVertical: the renderer's upsampling kernels
// (render/upsample_kernel.h) on one 640x480 stereo pair rendered at background_scale 4 (two
// reduced images of 160 x 120 samples widened 4 ×; then 2 × 480 output rows interpolated
// with noise), on every SIMD target (common/simd.h; argument: the target's index, named in
// the label). Beside them the hand-written kernels the Highway ones replaced
// (bench/upsample_intrinsics.h; *Intrinsics: the widening's SSE2 loop, and the vertical
// rows' paths 0 AVX-512, 1 AVX2, 2 SSE2), checked to give the same bytes, until
// docs/simd.md's comparison is accepted. Inputs: seeded random DN and noise (the kernels'
// time does not depend on the values).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

#include "bench/simd_bench_util.h"
#include "bench/upsample_intrinsics.h"
#include "stereodock/render/upsample_kernel.h"

namespace stereodock::bench {
namespace {

constexpr int kImages = 2, kWidth = 640, kHeight = 480, kReducedW = 160, kReducedH = 120;
constexpr int kRowBytes = 3 * kWidth;
constexpr int kIntervals = (kReducedW - 2) / 2 * 2;  // as render/upsample.cc

struct UpsampleData {
  UpsampleData() {
    std::mt19937_64 rng(23);
    std::uniform_real_distribution<float> dn(0.0f, 255.0f);
    reduced.resize(static_cast<std::size_t>(kImages) * kReducedH * 3 * kReducedW);
    for (float& v : reduced) v = dn(rng);
    wide.resize(static_cast<std::size_t>(kImages) * kReducedH * kRowBytes);
    for (int r = 0; r < kImages * kReducedH; ++r)
      render::internal::WidenIntervalsX4Scalar(ReducedRow(r), kIntervals, WideRow(r) + 6);
    for (auto& h : wide) h = std::clamp<std::int16_t>(h, 0, 1020);  // the parts the widening does not write
    std::normal_distribution<float> z(0.0f, 6.0f);
    noise.resize(static_cast<std::size_t>(kHeight) * kRowBytes);
    for (auto& n : noise) n = static_cast<std::int8_t>(std::clamp(z(rng), -127.0f, 127.0f));
    for (int y = 0; y < kHeight; ++y) {
      const float sy = std::clamp((y + 0.5f) / 4 - 0.5f, 0.0f, static_cast<float>(kReducedH - 1));
      row0.push_back(std::min(static_cast<int>(sy), kReducedH - 1));
      row1.push_back(std::min(row0.back() + 1, kReducedH - 1));
      w1.push_back(static_cast<std::int16_t>((sy - row0.back()) * 16 + 0.5f));
    }
    out.resize(static_cast<std::size_t>(kImages) * kHeight * kRowBytes);
  }
  const float* ReducedRow(int r) const { return &reduced[static_cast<std::size_t>(r) * 3 * kReducedW]; }
  std::int16_t* WideRow(int r) { return &wide[static_cast<std::size_t>(r) * kRowBytes]; }

  std::vector<float> reduced;
  std::vector<std::int16_t> wide;
  std::vector<std::int8_t> noise;
  std::vector<int> row0, row1;
  std::vector<std::int16_t> w1;
  std::vector<std::uint8_t> out;
};

UpsampleData& Data() {
  static UpsampleData d;
  return d;
}

// Both images' rows widened by `widen` (src, dst of pixel 2).
template <class Widen>
void WidenAll(UpsampleData& d, Widen widen) {
  for (int r = 0; r < kImages * kReducedH; ++r) widen(d.ReducedRow(r), d.WideRow(r) + 6);
}

// Both images' output rows by `row` (h0, h1, w0, w1, nz, dst).
template <class Row>
void VerticalAll(UpsampleData& d, Row row) {
  for (int c = 0; c < kImages; ++c) {
    for (int y = 0; y < kHeight; ++y) {
      const std::int16_t w1 = d.w1[y], w0 = static_cast<std::int16_t>(16 - w1);
      row(d.WideRow(c * kReducedH + d.row0[y]), d.WideRow(c * kReducedH + d.row1[y]), w0, w1,
          &d.noise[static_cast<std::size_t>(y) * kRowBytes],
          &d.out[(static_cast<std::size_t>(c) * kHeight + y) * kRowBytes]);
    }
  }
}

void BM_UpsampleWiden(benchmark::State& state) {
  const BenchTarget target(state);
  UpsampleData& d = Data();
  for (auto _ : state) {
    WidenAll(d, [](const float* src, std::int16_t* dst) { render::internal::WidenIntervalsX4(src, kIntervals, dst); });
    benchmark::DoNotOptimize(d.wide.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());  // stereo pairs
}
BENCHMARK(BM_UpsampleWiden)->ArgName("target")->Apply(EverySimdTarget)->Unit(benchmark::kMicrosecond);

void BM_UpsampleVertical(benchmark::State& state) {
  const BenchTarget target(state);
  UpsampleData& d = Data();
  for (auto _ : state) {
    VerticalAll(d, [](const std::int16_t* h0, const std::int16_t* h1, std::int16_t w0, std::int16_t w1,
                      const std::int8_t* nz, std::uint8_t* dst) {
      render::internal::VerticalRow(h0, h1, w0, w1, nz, dst, kRowBytes);
    });
    benchmark::DoNotOptimize(d.out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_UpsampleVertical)->ArgName("target")->Apply(EverySimdTarget)->Unit(benchmark::kMicrosecond);

#if defined(__x86_64__) && defined(__GNUC__)
void BM_UpsampleWidenIntrinsics(benchmark::State& state) {
  UpsampleData& d = Data();
  const std::vector<std::int16_t> want = d.wide;  // the reference's (the constructor)
  WidenAll(d, [](const float* src, std::int16_t* dst) {
    upsample_intrinsics::WidenIntervalsX4Sse2(src, kReducedW, dst);
  });
  if (d.wide != want) {
    state.SkipWithError("the intrinsics give other values");
    return;
  }
  for (auto _ : state) {
    WidenAll(d, [](const float* src, std::int16_t* dst) {
      upsample_intrinsics::WidenIntervalsX4Sse2(src, kReducedW, dst);
    });
    benchmark::DoNotOptimize(d.wide.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel("sse2 intrinsics");
}
BENCHMARK(BM_UpsampleWidenIntrinsics)->Unit(benchmark::kMicrosecond);

void BM_UpsampleVerticalIntrinsics(benchmark::State& state) {
  const int path = static_cast<int>(state.range(0));
  if (!upsample_intrinsics::PathAvailable(path)) {
    state.SkipWithError("the CPU lacks this path's instructions");
    return;
  }
  UpsampleData& d = Data();
  auto old_rows = [path](const std::int16_t* h0, const std::int16_t* h1, std::int16_t w0, std::int16_t w1,
                         const std::int8_t* nz, std::uint8_t* dst) {
    upsample_intrinsics::VerticalRow(path, h0, h1, w0, w1, nz, dst, kRowBytes);
  };
  VerticalAll(d, [](const std::int16_t* h0, const std::int16_t* h1, std::int16_t w0, std::int16_t w1,
                    const std::int8_t* nz, std::uint8_t* dst) {
    render::internal::VerticalRowScalar(h0, h1, w0, w1, nz, dst, kRowBytes);
  });
  const std::vector<std::uint8_t> want = d.out;
  VerticalAll(d, old_rows);
  if (d.out != want) {
    state.SkipWithError("the intrinsics give other bytes");
    return;
  }
  for (auto _ : state) {
    VerticalAll(d, old_rows);
    benchmark::DoNotOptimize(d.out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(upsample_intrinsics::PathName(path));
}
BENCHMARK(BM_UpsampleVerticalIntrinsics)->ArgName("path")->DenseRange(0, 2)->Unit(benchmark::kMicrosecond);
#endif

}  // namespace
}  // namespace stereodock::bench
