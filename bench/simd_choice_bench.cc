// BM_SimdChoice*: the measurement behind docs/simd.md's choice of SIMD library. One kernel, a
// row of the frame guard's digest (eight FNV-1a lanes over 64-bit words, and the byte sum),
// written once with Highway (here, dynamic dispatch over its targets) and once with xsimd
// (bench/simd_choice_xsimd.h, one file per architecture), against today's hand-written
// kernels (FrameGuard::Digest8U: AVX-512 where the CPU has it, else scalar multiplies and
// SSE2 psadbw) in the same run. Every variant's digest of the benchmark pair is checked
// against FrameGuard::Digest8U before it is timed.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "bench/simd_choice_bench.cc"
#include <hwy/foreach_target.h>  // re-includes this file once per Highway target
#include <hwy/highway.h>

#include <cstring>

HWY_BEFORE_NAMESPACE();
namespace stereodock::bench::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// Eight u64 lanes in 64 / (8 · lanes) vectors: the lanes are the scalar code's h[0..7].
std::size_t HwyDigestRow(const unsigned char* p, std::size_t row_bytes, std::uint64_t* h, std::uint64_t* total) {
#if HWY_TARGET == HWY_SCALAR || HWY_TARGET == HWY_EMU128
  // Highway's fallback (HWY_SCALAR with GCC < 12.3: one lane, no byte-to-word casts): plain
  // C++ steps.
  std::size_t i = 0;
  for (; i + 64 <= row_bytes; i += 64) {
    for (int k = 0; k < 8; ++k) {
      std::uint64_t w;
      std::memcpy(&w, p + i + 8 * k, 8);
      h[k] = (h[k] ^ w) * 1099511628211ull;
    }
    for (int b = 0; b < 64; ++b) *total += p[i + b];
  }
  return i;
#else
  const hn::CappedTag<std::uint64_t, 8> d64;
  const hn::Repartition<std::uint8_t, decltype(d64)> d8;
  constexpr std::size_t kN = hn::MaxLanes(d64);
  constexpr std::size_t kVecs = 8 / kN;
  using V = hn::Vec<decltype(d64)>;
  V hv[kVecs];
  for (std::size_t k = 0; k < kVecs; ++k) hv[k] = hn::LoadU(d64, h + k * kN);
  const V prime = hn::Set(d64, 1099511628211ull);
  V sum = hn::Zero(d64);
  std::size_t i = 0;
  for (; i + 64 <= row_bytes; i += 64) {
    for (std::size_t k = 0; k < kVecs; ++k) {
      const auto w8 = hn::LoadU(d8, p + i + 8 * kN * k);
      hv[k] = hn::Mul(hn::Xor(hv[k], hn::BitCast(d64, w8)), prime);
      sum = hn::Add(sum, hn::SumsOf8(w8));
    }
  }
  for (std::size_t k = 0; k < kVecs; ++k) hn::StoreU(hv[k], d64, h + k * kN);
  *total += hn::GetLane(hn::SumOfLanes(d64, sum));
  return i;
#endif
}

}  // namespace stereodock::bench::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include <cstring>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "bench/bench_scene.h"
#include "bench/simd_choice_xsimd.h"
#include "stereodock/common/cpu_features.h"
#include "stereodock/estimation/frame_guard.h"

namespace stereodock::bench {
namespace {

HWY_EXPORT(HwyDigestRow);
std::size_t HwyDispatchedDigestRow(const unsigned char* p, std::size_t row_bytes, std::uint64_t* h,
                                   std::uint64_t* total) {
  return HWY_DYNAMIC_DISPATCH(HwyDigestRow)(p, row_bytes, h, total);
}

// Today's non-AVX-512 row (FrameGuard::Digest8U's loop): scalar multiplies, SSE2 psadbw.
std::size_t TodaySse2DigestRow(const unsigned char* p, std::size_t row_bytes, std::uint64_t* h,
                               std::uint64_t* total) {
  std::size_t i = 0;
#if defined(__SSE2__)
  __m128i sum = _mm_setzero_si128();
  for (; i + 64 <= row_bytes; i += 64) {
    std::uint64_t w[8];
    std::memcpy(w, p + i, sizeof w);
    for (int k = 0; k < 8; ++k) h[k] = (h[k] ^ w[k]) * 1099511628211ull;
    for (int k = 0; k < 8; k += 2) {
      const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + i + 8 * k));
      sum = _mm_add_epi64(sum, _mm_sad_epu8(v, _mm_setzero_si128()));
    }
  }
  *total += static_cast<std::uint64_t>(_mm_cvtsi128_si64(sum)) +
            static_cast<std::uint64_t>(_mm_cvtsi128_si64(_mm_unpackhi_epi64(sum, sum)));
#else
  (void)p, (void)row_bytes, (void)h, (void)total;
#endif
  return i;
}

// FrameGuard::Digest8U for an 8-bit image with `row` for the 64-byte blocks of each row.
estimation::FrameGuard::Digest DigestWith(const cv::Mat& image, DigestRowFn row) {
  constexpr std::uint64_t kPrime = 1099511628211ull;
  std::uint64_t h[8];
  for (int k = 0; k < 8; ++k) h[k] = 1469598103934665603ull + 0x9e3779b97f4a7c15ull * k;
  std::uint64_t total = 0;
  const std::size_t row_bytes = image.cols * image.elemSize();
  for (int y = 0; y < image.rows; ++y) {
    const unsigned char* p = image.ptr<unsigned char>(y);
    for (std::size_t i = row(p, row_bytes, h, &total); i < row_bytes; ++i) {
      h[0] = (h[0] ^ p[i]) * kPrime;
      total += p[i];
    }
  }
  estimation::FrameGuard::Digest d;
  d.hash = h[0];
  for (int k = 1; k < 8; ++k) d.hash = (d.hash ^ h[k]) * kPrime;
  d.mean = static_cast<double>(total) / (static_cast<double>(row_bytes) * image.rows);
  return d;
}

void CheckSame(const BenchScene& s, DigestRowFn row, const std::string& name) {
  for (int c = 0; c < 2; ++c) {
    const auto want = estimation::FrameGuard::Digest8U(s.images.image[c]);
    const auto got = DigestWith(s.images.image[c], row);
    if (got.hash != want.hash || got.mean != want.mean) {
      std::fprintf(stderr, "simd_choice_bench: %s gives another digest\n", name.c_str());
      std::abort();
    }
  }
}

void BM_SimdChoiceToday(benchmark::State& state) {
  const BenchScene& s = Scene();
  for (auto _ : state)
    for (int c = 0; c < 2; ++c) benchmark::DoNotOptimize(estimation::FrameGuard::Digest8U(s.images.image[c]));
  state.SetLabel(internal::CpuHasAvx512() ? "avx512 intrinsics" : "scalar+sse2");
}
BENCHMARK(BM_SimdChoiceToday)->Unit(benchmark::kMicrosecond);

void RunRow(benchmark::State& state, DigestRowFn row, const std::string& name) {
  const BenchScene& s = Scene();
  CheckSame(s, row, name);
  for (auto _ : state)
    for (int c = 0; c < 2; ++c) benchmark::DoNotOptimize(DigestWith(s.images.image[c], row));
  state.SetLabel(name);
}

void BM_SimdChoiceTodaySse2(benchmark::State& state) { RunRow(state, &TodaySse2DigestRow, "today scalar+sse2"); }
BENCHMARK(BM_SimdChoiceTodaySse2)->Unit(benchmark::kMicrosecond);

// One benchmark per Highway target this CPU runs (forced through Highway's own switch).
void BM_SimdChoiceHighway(benchmark::State& state) {
  const std::int64_t target = state.range(0);
  if (!(hwy::SupportedTargets() & target)) {
    state.SkipWithError("CPU lacks the target");
    return;
  }
  hwy::SetSupportedTargetsForTest(target);
  RunRow(state, &HwyDispatchedDigestRow, std::string("highway ") + hwy::TargetName(target));
  hwy::SetSupportedTargetsForTest(0);
}
void HighwayTargets(benchmark::internal::Benchmark* b) {
  for (const std::int64_t t : hwy::SupportedAndGeneratedTargets()) b->Arg(t);
}
BENCHMARK(BM_SimdChoiceHighway)->Apply(HighwayTargets)->Unit(benchmark::kMicrosecond);

void BM_SimdChoiceXsimd(benchmark::State& state) {
  const int arch = static_cast<int>(state.range(0));
  const DigestRowFn rows[3] = {XsimdDigestRowSse2(), XsimdDigestRowAvx2(), XsimdDigestRowAvx512()};
  const bool cpu[3] = {true, internal::CpuHasAvx2(), internal::CpuHasAvx512()};
  const char* names[3] = {"xsimd sse2", "xsimd avx2", "xsimd avx512bw"};
  if (!rows[arch] || !cpu[arch]) {
    state.SkipWithError("not built or CPU lacks it");
    return;
  }
  RunRow(state, rows[arch], names[arch]);
}
BENCHMARK(BM_SimdChoiceXsimd)->DenseRange(0, 2)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace stereodock::bench
#endif  // HWY_ONCE
