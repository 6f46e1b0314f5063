// BM_FitnessEval: one candidate scored on both images, near the true pose (arg 0, the
// tracking case) and over random candidates of the search space (arg 1, the re-seeded
// part of every generation). BM_FitnessEvalReference runs the obvious double-precision
// implementation on the same candidates so that the ratio is machine-independent. Argument
// `rig` (bench/bench_scene.h): on a distorted rig BM_FitnessEval scores as the RM-GA does,
// through the ideal rig on the remapped codes (docs/fitness.md §2a), and the reference goes
// through the lens model on the cameras' own codes (what every candidate cost before).
// BM_FitnessSection: the section sums of one sphere (inner + outer, 64 + 64 points) on every
// SIMD target (estimation/fitness_section.h), beside the hand-written SSE2/AVX2 kernels they
// replaced (BM_FitnessSectionIntrinsics, kept until docs/simd.md's comparison is accepted).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <random>
#include <string>
#include <vector>
#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#endif

#include "bench/bench_scene.h"
#include "bench/simd_bench_util.h"
#include "stereodock/common/cpu_features.h"
#include "stereodock/estimation/fitness.h"
#include "stereodock/estimation/fitness_section.h"
#include "stereodock/estimation/sample_pattern.h"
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


// One sphere of radius 24 px: wholly inside the left image (arg 0), or across its left border
// (arg 1, clipped).
struct SectionCase {
  estimation::SamplePattern pattern;
  std::vector<float> inner_u, inner_v, outer_u, outer_v;  // padded
  estimation::internal::SectionMap map;
  estimation::internal::CodeRaster raster;
  bool clip;
};

std::vector<float> PadSection(const std::vector<float>& v) {
  constexpr std::size_t kPad = estimation::internal::kSectionPadding;
  std::vector<float> out(v);
  out.resize((v.size() + kPad - 1) / kPad * kPad, 0.0f);
  return out;
}

SectionCase MakeSectionCase(bool clip) {
  const BenchScene& s = Scene();
  SectionCase c;
  c.pattern = estimation::MakeSunflowerPattern(64, 64, estimation::FitnessOptions{}.outer_scale);
  c.inner_u = PadSection(c.pattern.inner_u);
  c.inner_v = PadSection(c.pattern.inner_v);
  c.outer_u = PadSection(c.pattern.outer_u);
  c.outer_v = PadSection(c.pattern.outer_v);
  const cv::Mat& code = s.codes.code[0];
  c.raster = {code.data, static_cast<int>(code.step), code.cols, code.rows};
  const double r = 24.0, ext = r * 2.0 * estimation::FitnessOptions{}.outer_scale;
  const double cx = clip ? 10.0 : 320.0, cy = 240.0;
  c.map.x0 = static_cast<int>(std::floor(cx - ext)) - 1;
  c.map.y0 = static_cast<int>(std::floor(cy - ext)) - 1;
  c.map.ox = static_cast<float>(cx - c.map.x0);
  c.map.oy = static_cast<float>(cy - c.map.y0);
  c.map.m00 = static_cast<float>(r);
  c.map.m01 = 0.3f;
  c.map.m10 = -0.3f;
  c.map.m11 = static_cast<float>(r * 0.9);
  c.clip = clip;
  return c;
}

void BM_FitnessSection(benchmark::State& state) {
  const SectionCase c = MakeSectionCase(state.range(1) != 0);
  const BenchTarget target(state);
  std::uint32_t sum = 0;
  const estimation::internal::SectionPoints sections[2] = {{c.inner_u.data(), c.inner_v.data(), 64},
                                                           {c.outer_u.data(), c.outer_v.data(), 64}};
  // Three spheres (bits) in one call, as the fitness makes it for a candidate's pairs.
  const estimation::internal::SectionJob jobs[3] = {
      {c.map, c.raster, 1, c.clip}, {c.map, c.raster, 2, c.clip}, {c.map, c.raster, 4, c.clip}};
  for (auto _ : state) {
    std::uint32_t sums[6];
    estimation::internal::SumSections(jobs, 3, sections, 2, sums);
    for (const std::uint32_t x : sums) sum += x;
  }
  benchmark::DoNotOptimize(sum);
  state.SetItemsProcessed(state.iterations());
}
void SectionTargets(benchmark::internal::Benchmark* b) {
  for (int clip = 0; clip < 2; ++clip)
    for (std::size_t i = 0; i < simd::AvailableTargets().size(); ++i) b->Args({static_cast<int>(i), clip});
}
BENCHMARK(BM_FitnessSection)->ArgNames({"target", "clip"})->Apply(SectionTargets)->Unit(benchmark::kNanosecond);

#if defined(__x86_64__) && defined(__GNUC__)
// The hand-written section sum before the SIMD layer (SumSection in estimation/fitness.cc at
// 5316e94): pass 1 with AVX2 where the CPU has it, else SSE2; pass 2 the same gather.
template <bool kClip>
__attribute__((target("avx2"))) void IntrinsicsOffsetsAvx2(const estimation::internal::SectionMap& m, const float* u,
                                                           const float* v, int count, int step, int base, int x_lo,
                                                           int x_hi, int y_lo, int y_hi, std::int32_t* offset,
                                                           std::int32_t* keep) {
  const __m256 ox = _mm256_set1_ps(m.ox), oy = _mm256_set1_ps(m.oy);
  const __m256 m00 = _mm256_set1_ps(m.m00), m01 = _mm256_set1_ps(m.m01);
  const __m256 m10 = _mm256_set1_ps(m.m10), m11 = _mm256_set1_ps(m.m11);
  const __m256i weights = _mm256_set1_epi32(1 | (step << 16));
  const __m256i vbase = _mm256_set1_epi32(base);
  const __m256i xlo = _mm256_set1_epi32(x_lo - 1), xhi = _mm256_set1_epi32(x_hi);
  const __m256i ylo = _mm256_set1_epi32(y_lo - 1), yhi = _mm256_set1_epi32(y_hi);
  const __m256i byte = _mm256_set1_epi32(0xFF);
  for (int j = 0; j < count; j += 8) {
    const __m256 uj = _mm256_loadu_ps(u + j), vj = _mm256_loadu_ps(v + j);
    const __m256 x = _mm256_add_ps(ox, _mm256_add_ps(_mm256_mul_ps(m00, uj), _mm256_mul_ps(m01, vj)));
    const __m256 y = _mm256_add_ps(oy, _mm256_add_ps(_mm256_mul_ps(m10, uj), _mm256_mul_ps(m11, vj)));
    const __m256i ix = _mm256_cvttps_epi32(x), iy = _mm256_cvttps_epi32(y);
    __m256i off = _mm256_add_epi32(_mm256_madd_epi16(_mm256_or_si256(ix, _mm256_slli_epi32(iy, 16)), weights), vbase);
    if constexpr (kClip) {
      const __m256i on = _mm256_and_si256(_mm256_and_si256(_mm256_cmpgt_epi32(ix, xlo), _mm256_cmpgt_epi32(xhi, ix)),
                                          _mm256_and_si256(_mm256_cmpgt_epi32(iy, ylo), _mm256_cmpgt_epi32(yhi, iy)));
      off = _mm256_and_si256(off, on);
      _mm256_store_si256(reinterpret_cast<__m256i*>(keep + j), _mm256_and_si256(on, byte));
    }
    _mm256_store_si256(reinterpret_cast<__m256i*>(offset + j), off);
  }
}

template <bool kClip>
std::uint32_t IntrinsicsSumSection(const estimation::internal::SectionMap& m, const float* pu, const float* pv, int n,
                                   const std::uint8_t* data, int step, int width, int height, std::uint32_t mask,
                                   bool avx2) {
  constexpr int kChunk = 64;
  const int x_lo = -m.x0, x_hi = width - m.x0, y_lo = -m.y0, y_hi = height - m.y0;
  const int base = m.y0 * step + m.x0;
  alignas(32) std::int32_t offset[kChunk];
  alignas(32) std::int32_t keep[kChunk];
  std::uint32_t sum = 0;
  for (int first = 0; first < n; first += kChunk) {
    const int count = std::min(kChunk, n - first);
    const float* u = pu + first;
    const float* v = pv + first;
    if (avx2) {
      IntrinsicsOffsetsAvx2<kClip>(m, u, v, count, step, base, x_lo, x_hi, y_lo, y_hi, offset, keep);
    } else {
      const __m128 ox = _mm_set1_ps(m.ox), oy = _mm_set1_ps(m.oy);
      const __m128 m00 = _mm_set1_ps(m.m00), m01 = _mm_set1_ps(m.m01);
      const __m128 m10 = _mm_set1_ps(m.m10), m11 = _mm_set1_ps(m.m11);
      const __m128i weights = _mm_set1_epi32(1 | (step << 16));
      const __m128i vbase = _mm_set1_epi32(base);
      const __m128i xlo = _mm_set1_epi32(x_lo - 1), xhi = _mm_set1_epi32(x_hi);
      const __m128i ylo = _mm_set1_epi32(y_lo - 1), yhi = _mm_set1_epi32(y_hi);
      const __m128i byte = _mm_set1_epi32(0xFF);
      for (int j = 0; j < count; j += 4) {
        const __m128 uj = _mm_loadu_ps(u + j), vj = _mm_loadu_ps(v + j);
        const __m128 x = _mm_add_ps(ox, _mm_add_ps(_mm_mul_ps(m00, uj), _mm_mul_ps(m01, vj)));
        const __m128 y = _mm_add_ps(oy, _mm_add_ps(_mm_mul_ps(m10, uj), _mm_mul_ps(m11, vj)));
        const __m128i ix = _mm_cvttps_epi32(x), iy = _mm_cvttps_epi32(y);
        __m128i off = _mm_add_epi32(_mm_madd_epi16(_mm_or_si128(ix, _mm_slli_epi32(iy, 16)), weights), vbase);
        if constexpr (kClip) {
          const __m128i on = _mm_and_si128(_mm_and_si128(_mm_cmpgt_epi32(ix, xlo), _mm_cmpgt_epi32(xhi, ix)),
                                           _mm_and_si128(_mm_cmpgt_epi32(iy, ylo), _mm_cmpgt_epi32(yhi, iy)));
          off = _mm_and_si128(off, on);
          _mm_store_si128(reinterpret_cast<__m128i*>(keep + j), _mm_and_si128(on, byte));
        }
        _mm_store_si128(reinterpret_cast<__m128i*>(offset + j), off);
      }
    }
    std::uint32_t s0 = 0, s1 = 0, s2 = 0, s3 = 0;
    const int full = count & ~3;
    int j = 0;
    for (; j < full; j += 4) {
      if constexpr (kClip) {
        s0 += data[offset[j]] & mask & keep[j];
        s1 += data[offset[j + 1]] & mask & keep[j + 1];
        s2 += data[offset[j + 2]] & mask & keep[j + 2];
        s3 += data[offset[j + 3]] & mask & keep[j + 3];
      } else {
        s0 += data[offset[j]] & mask;
        s1 += data[offset[j + 1]] & mask;
        s2 += data[offset[j + 2]] & mask;
        s3 += data[offset[j + 3]] & mask;
      }
    }
    for (; j < count; ++j) s0 += data[offset[j]] & mask & (kClip ? keep[j] : 0xFF);
    sum += (s0 + s1) + (s2 + s3);
  }
  return sum;
}

// Inner and outer sums of one sphere, as the old CountPlanned made them (both inlined there);
// not inlined here, so that the compiler cannot share pass 1 across the benchmark's three mask
// bits, which the fitness never can (each sphere has its own map).
__attribute__((noinline)) void IntrinsicsSumSections(const SectionCase& c, std::uint32_t bit, bool avx2,
                                                     std::uint32_t* sums) {
  const auto& r = c.raster;
  if (c.clip) {
    sums[0] = IntrinsicsSumSection<true>(c.map, c.inner_u.data(), c.inner_v.data(), 64, r.data, r.step, r.width,
                                         r.height, bit, avx2);
    sums[1] = IntrinsicsSumSection<true>(c.map, c.outer_u.data(), c.outer_v.data(), 64, r.data, r.step, r.width,
                                         r.height, bit, avx2);
  } else {
    sums[0] = IntrinsicsSumSection<false>(c.map, c.inner_u.data(), c.inner_v.data(), 64, r.data, r.step, r.width,
                                          r.height, bit, avx2);
    sums[1] = IntrinsicsSumSection<false>(c.map, c.outer_u.data(), c.outer_v.data(), 64, r.data, r.step, r.width,
                                          r.height, bit, avx2);
  }
}

// Argument `avx2` 1: the AVX2 pass 1 (where the CPU has it); 0: SSE2.
void BM_FitnessSectionIntrinsics(benchmark::State& state) {
  const bool avx2 = state.range(0) != 0;
  const SectionCase c = MakeSectionCase(state.range(1) != 0);
  if (avx2 && !internal::CpuHasAvx2()) {
    state.SkipWithError("the CPU has no AVX2");
    return;
  }
  const estimation::internal::SectionPoints sections[2] = {{c.inner_u.data(), c.inner_v.data(), 64},
                                                           {c.outer_u.data(), c.outer_v.data(), 64}};
  for (std::uint32_t bit = 1; bit <= 4; bit <<= 1) {  // the same sums as the layer's
    const estimation::internal::SectionJob job{c.map, c.raster, bit, c.clip};
    std::uint32_t sums[2], old[2];
    estimation::internal::SumSections(&job, 1, sections, 2, sums);
    IntrinsicsSumSections(c, bit, avx2, old);
    if (old[0] != sums[0] || old[1] != sums[1]) {
      state.SkipWithError("the intrinsics give another sum");
      return;
    }
  }
  std::uint32_t sum = 0;
  for (auto _ : state) {
    for (std::uint32_t bit = 1; bit <= 4; bit <<= 1) {
      std::uint32_t sums[2];
      IntrinsicsSumSections(c, bit, avx2, sums);
      sum += sums[0] + sums[1];
    }
  }
  benchmark::DoNotOptimize(sum);
  state.SetLabel(avx2 ? "avx2 intrinsics" : "sse2 intrinsics");
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_FitnessSectionIntrinsics)->ArgNames({"avx2", "clip"})->ArgsProduct({{1, 0}, {0, 1}})
    ->Unit(benchmark::kNanosecond);
#endif

}  // namespace
}  // namespace stereodock::bench
