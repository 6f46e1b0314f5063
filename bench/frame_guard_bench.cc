// BM_FrameGuard: the frame guard's check of one 640x480 stereo pair (content hash for freeze
// detection + mean for black detection), against the first implementation in the same run
// (serial FNV-1a chain, then cv::mean). Figures in docs/benchmarks.md. BM_FrameGuardDigest:
// its digest on every SIMD target (estimation/frame_digest.h) against the hand-written
// intrinsics it replaced (kept here until docs/simd.md's comparison is accepted).
#include <cstring>

#include <benchmark/benchmark.h>
#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#endif

#include "bench/bench_scene.h"
#include "bench/simd_bench_util.h"
#include "stereodock/common/avx512_kernels.h"
#include "stereodock/common/cpu_features.h"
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

void BM_FrameGuardDigest(benchmark::State& state) {
  const BenchScene& s = Scene();
  const BenchTarget target(state);
  for (auto _ : state)
    for (int c = 0; c < 2; ++c) benchmark::DoNotOptimize(estimation::FrameGuard::Digest8U(s.images.image[c]));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_FrameGuardDigest)->Apply(EverySimdTarget)->Unit(benchmark::kMicrosecond);

// The hand-written digest before the SIMD layer (FrameGuard::Digest8U at 5316e94): AVX-512
// rows where the CPU has it, else scalar multiplies with SSE2 psadbw.
#if defined(__x86_64__) && defined(__GNUC__)
STEREODOCK_AVX512_KERNELS_BEGIN  // GCC 12 bug 105593 (common/avx512_kernels.h)
__attribute__((target("avx512f,avx512bw,avx512dq"))) std::size_t IntrinsicsDigestRowAvx512(
    const unsigned char* p, std::size_t row_bytes, std::uint64_t prime, std::uint64_t* h, std::uint64_t* total) {
  __m512i hv = _mm512_loadu_si512(h);
  const __m512i vp = _mm512_set1_epi64(static_cast<long long>(prime));
  __m512i sum = _mm512_setzero_si512();
  std::size_t i = 0;
  for (; i + 64 <= row_bytes; i += 64) {
    const __m512i w = _mm512_loadu_si512(p + i);
    hv = _mm512_mullo_epi64(_mm512_xor_si512(hv, w), vp);
    sum = _mm512_add_epi64(sum, _mm512_sad_epu8(w, _mm512_setzero_si512()));
  }
  _mm512_storeu_si512(h, hv);
  *total += static_cast<std::uint64_t>(_mm512_reduce_add_epi64(sum));
  return i;
}
STEREODOCK_AVX512_KERNELS_END

estimation::FrameGuard::Digest IntrinsicsDigest8U(const cv::Mat& image, bool avx512) {
  constexpr std::uint64_t kPrime = 1099511628211ull;
  constexpr int kLanes = 8;
  std::uint64_t h[kLanes];
  for (int k = 0; k < kLanes; ++k) h[k] = 1469598103934665603ull + 0x9e3779b97f4a7c15ull * k;
  std::uint64_t total = 0;
  const std::size_t row_bytes = image.cols * image.elemSize();
  for (int y = 0; y < image.rows; ++y) {
    const unsigned char* p = image.ptr<unsigned char>(y);
    std::size_t i = 0;
    if (avx512) i = IntrinsicsDigestRowAvx512(p, row_bytes, kPrime, h, &total);
    __m128i sum = _mm_setzero_si128();
    for (; i + 8 * kLanes <= row_bytes; i += 8 * kLanes) {
      std::uint64_t w[kLanes];
      std::memcpy(w, p + i, sizeof w);
      for (int k = 0; k < kLanes; ++k) h[k] = (h[k] ^ w[k]) * kPrime;
      for (int k = 0; k < kLanes; k += 2) {
        const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + i + 8 * k));
        sum = _mm_add_epi64(sum, _mm_sad_epu8(v, _mm_setzero_si128()));
      }
    }
    total += static_cast<std::uint64_t>(_mm_cvtsi128_si64(sum)) +
             static_cast<std::uint64_t>(_mm_cvtsi128_si64(_mm_unpackhi_epi64(sum, sum)));
    for (; i < row_bytes; ++i) {
      h[0] = (h[0] ^ p[i]) * kPrime;
      total += p[i];
    }
  }
  estimation::FrameGuard::Digest d;
  d.hash = h[0];
  for (int k = 1; k < kLanes; ++k) d.hash = (d.hash ^ h[k]) * kPrime;
  d.mean = static_cast<double>(total) / (static_cast<double>(row_bytes) * image.rows);
  return d;
}

// Argument 1: the AVX-512 rows (where the CPU has them); 0: the scalar + SSE2 path.
void BM_FrameGuardDigestIntrinsics(benchmark::State& state) {
  const BenchScene& s = Scene();
  const bool avx512 = state.range(0) == 1;
  if (avx512 && !internal::CpuHasAvx512()) {
    state.SkipWithError("the CPU has no AVX-512");
    return;
  }
  for (int c = 0; c < 2; ++c) {  // the same digest as the layer's
    const auto want = estimation::FrameGuard::Digest8U(s.images.image[c]);
    const auto got = IntrinsicsDigest8U(s.images.image[c], avx512);
    if (got.hash != want.hash || got.mean != want.mean) {
      state.SkipWithError("the intrinsics give another digest");
      return;
    }
  }
  for (auto _ : state)
    for (int c = 0; c < 2; ++c) benchmark::DoNotOptimize(IntrinsicsDigest8U(s.images.image[c], avx512));
  state.SetLabel(avx512 ? "avx512 intrinsics" : "scalar+sse2 intrinsics");
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_FrameGuardDigestIntrinsics)->Arg(1)->Arg(0)->Unit(benchmark::kMicrosecond);
#endif

}  // namespace
}  // namespace stereodock::bench
