// BM_TraceBoxLanes: the renderer's box-tracing kernel (render/box_kernel.h) on 4096 lane
// batches of 8 rays (32768 rays; a frame's disagreeing cells hold a few thousand), on every
// SIMD target (common/simd.h; argument: the target's index, named in the label). Beside it
// the hand-written AVX2 kernel the Highway one replaced (BM_TraceBoxLanesIntrinsics: the
// code of render/boxes.cc at ba294ee, TraceBoxesAvx2, with render/avx2_math.h's helpers),
// checked to give the same values, until docs/simd.md's comparison is accepted. Inputs:
// seeded random rays from a camera 0.8 m in front of the block, aimed at the block, the hole
// and the plate.
#include <benchmark/benchmark.h>

#include <cstring>
#include <random>
#include <vector>

#include "bench/simd_bench_util.h"
#include "stereodock/render/avx2_math.h"
#include "stereodock/render/box_kernel.h"

namespace stereodock::bench {
namespace {

using render::internal::BoxConsts;
using render::internal::BoxLanes;
using render::internal::V3;

constexpr int kBatches = 4096;

struct BoxData {
  BoxData() {
    std::mt19937_64 rng(29);
    std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
    const float a = 0.1f, ca = std::cos(a), sa = std::sin(a);  // a camera turned by 0.1 rad
    k.R_MC.r0 = V3(ca, -sa, 0.0f);
    k.R_MC.r1 = V3(sa, ca, 0.0f);
    k.R_MC.r2 = V3(0.0f, 0.0f, 1.0f);
    k.o_M = V3(-0.8f, 0.02f, -0.03f);
    k.block_lo = V3(0.0f, -0.1f, -0.1f);
    k.block_hi = V3(0.15f, 0.1f, 0.1f);
    k.plate_lo = V3(0.15f, -0.4f, -0.4f);
    k.plate_hi = V3(0.17f, 0.4f, 0.4f);
    k.hole_y = 0.0f, k.hole_z = 0.0f, k.hole_r = 0.04f;
    const render::internal::M3 R_CM = k.R_MC.Transposed();
    lanes.resize(kBatches);
    for (BoxLanes& bl : lanes) {
      for (int i = 0; i < 8; ++i) {
        const V3 p(0.0f, 0.3f * unit(rng), 0.3f * unit(rng));
        const V3 d_C = R_CM * (p - k.o_M);
        bl.dx[i] = d_C.x, bl.dy[i] = d_C.y, bl.dz[i] = d_C.z;
        bl.bits[i] = static_cast<std::int32_t>(rng() % 4) - (rng() % 8 == 0 ? 1 : 0);
      }
    }
  }
  BoxConsts k{};
  std::vector<BoxLanes> lanes;
};

BoxData& Data() {
  static BoxData d;
  return d;
}

void BM_TraceBoxLanes(benchmark::State& state) {
  const BenchTarget target(state);
  BoxData& d = Data();
  for (auto _ : state) {
    for (BoxLanes& bl : d.lanes) render::internal::TraceBoxLanes(d.k, &bl);
    benchmark::DoNotOptimize(d.lanes.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * kBatches);  // batches of 8 rays
}
BENCHMARK(BM_TraceBoxLanes)->ArgName("target")->Apply(EverySimdTarget)->Unit(benchmark::kMicrosecond);

#if defined(__x86_64__) && defined(__GNUC__)
namespace old {
using namespace render::internal;  // NOLINT: the old code's helpers (avx2_math.h)

STEREODOCK_AVX2 inline __m256 IntersectBox8(__m256 ox, __m256 oy, __m256 oz, __m256 ix, __m256 iy, __m256 iz,
                                           const V3& lo, const V3& hi, __m256* face) {
  const __m256 tx0 = _mm256_mul_ps(_mm256_sub_ps(_mm256_set1_ps(lo.x), ox), ix);
  const __m256 tx1 = _mm256_mul_ps(_mm256_sub_ps(_mm256_set1_ps(hi.x), ox), ix);
  const __m256 ty0 = _mm256_mul_ps(_mm256_sub_ps(_mm256_set1_ps(lo.y), oy), iy);
  const __m256 ty1 = _mm256_mul_ps(_mm256_sub_ps(_mm256_set1_ps(hi.y), oy), iy);
  const __m256 tz0 = _mm256_mul_ps(_mm256_sub_ps(_mm256_set1_ps(lo.z), oz), iz);
  const __m256 tz1 = _mm256_mul_ps(_mm256_sub_ps(_mm256_set1_ps(hi.z), oz), iz);
  const __m256 nx = Min8(tx0, tx1), fx = Max8(tx0, tx1);
  const __m256 ny = Min8(ty0, ty1), fy = Max8(ty0, ty1);
  const __m256 nz = Min8(tz0, tz1), fz = Max8(tz0, tz1);
  const __m256 tin = Max8(nx, Max8(ny, nz));
  const __m256 tout = Min8(fx, Min8(fy, fz));
  const __m256 zero = _mm256_setzero_ps();
  const __m256 ok = _mm256_and_ps(_mm256_cmp_ps(tin, tout, _CMP_LE_OQ), _mm256_cmp_ps(tin, zero, _CMP_NLE_UQ));
  const __m256 is_x = _mm256_cmp_ps(tin, nx, _CMP_EQ_OQ), is_y = _mm256_cmp_ps(tin, ny, _CMP_EQ_OQ);
  const __m256 fxs = Sel8(_mm256_cmp_ps(ix, zero, _CMP_GT_OQ), zero, _mm256_set1_ps(1.f));
  const __m256 fys = Sel8(_mm256_cmp_ps(iy, zero, _CMP_GT_OQ), _mm256_set1_ps(2.f), _mm256_set1_ps(3.f));
  const __m256 fzs = Sel8(_mm256_cmp_ps(iz, zero, _CMP_GT_OQ), _mm256_set1_ps(4.f), _mm256_set1_ps(5.f));
  *face = Sel8(is_x, fxs, Sel8(is_y, fys, fzs));
  return Sel8(ok, tin, _mm256_set1_ps(kNoHit));
}

STEREODOCK_AVX2 void TraceBoxesAvx2(const BoxConsts& k, BoxLanes* bl) {
  const __m256 cx = _mm256_load_ps(bl->dx), cy = _mm256_load_ps(bl->dy), cz = _mm256_load_ps(bl->dz);
  const M3& R = k.R_MC;
  const __m256 dx = Dot8(Splat8(R.r0.x), Splat8(R.r0.y), Splat8(R.r0.z), cx, cy, cz);
  const __m256 dy = Dot8(Splat8(R.r1.x), Splat8(R.r1.y), Splat8(R.r1.z), cx, cy, cz);
  const __m256 dz = Dot8(Splat8(R.r2.x), Splat8(R.r2.y), Splat8(R.r2.z), cx, cy, cz);
  const __m256 one = Splat8(1.f);
  const __m256 ix = _mm256_div_ps(one, dx), iy = _mm256_div_ps(one, dy), iz = _mm256_div_ps(one, dz);
  const __m256 ox = Splat8(k.o_M.x), oy = Splat8(k.o_M.y), oz = Splat8(k.o_M.z);
  const __m256i bits = _mm256_load_si256(reinterpret_cast<const __m256i*>(bl->bits));
  const __m256i zi = _mm256_setzero_si256();
  const __m256 want_block = _mm256_castsi256_ps(_mm256_cmpgt_epi32(_mm256_and_si256(bits, _mm256_set1_epi32(1)), zi));
  const __m256 want_plate = _mm256_castsi256_ps(_mm256_cmpgt_epi32(_mm256_and_si256(bits, _mm256_set1_epi32(2)), zi));
  __m256 fb, fp;
  const __m256 tb = IntersectBox8(ox, oy, oz, ix, iy, iz, k.block_lo, k.block_hi, &fb);
  const __m256 tp = IntersectBox8(ox, oy, oz, ix, iy, iz, k.plate_lo, k.plate_hi, &fp);
  const __m256 nohit = Splat8(kNoHit);
  const __m256 use_b = _mm256_and_ps(want_block, _mm256_cmp_ps(tb, nohit, _CMP_LT_OQ));
  const __m256 t1 = Sel8(use_b, tb, nohit);
  const __m256 qy = _mm256_sub_ps(_mm256_add_ps(oy, _mm256_mul_ps(dy, tb)), Splat8(k.hole_y));
  const __m256 qz = _mm256_sub_ps(_mm256_add_ps(oz, _mm256_mul_ps(dz, tb)), Splat8(k.hole_z));
  const __m256 in_hole = _mm256_and_ps(
      _mm256_and_ps(use_b, _mm256_cmp_ps(fb, _mm256_setzero_ps(), _CMP_EQ_OQ)),
      _mm256_cmp_ps(_mm256_add_ps(_mm256_mul_ps(qy, qy), _mm256_mul_ps(qz, qz)), Splat8(k.hole_r * k.hole_r), _CMP_LT_OQ));
  const __m256 use_p = _mm256_and_ps(want_plate, _mm256_cmp_ps(tp, t1, _CMP_LT_OQ));
  const __m256 t = Sel8(use_p, tp, t1);
  const __m256 face = Sel8(use_p, fp, fb);
  const __m256i which = _mm256_castps_si256(Sel8(use_p, _mm256_castsi256_ps(_mm256_set1_epi32(2)),
                                                 _mm256_and_ps(use_b, _mm256_castsi256_ps(_mm256_set1_epi32(1)))));
  _mm256_store_ps(bl->t, t);
  _mm256_store_si256(reinterpret_cast<__m256i*>(bl->face), _mm256_cvttps_epi32(face));
  _mm256_store_si256(reinterpret_cast<__m256i*>(bl->which), which);
  _mm256_store_si256(reinterpret_cast<__m256i*>(bl->hole), _mm256_castps_si256(in_hole));
}
}  // namespace old

void BM_TraceBoxLanesIntrinsics(benchmark::State& state) {
  if (!render::internal::HasAvx2()) {
    state.SkipWithError("the CPU lacks AVX2");
    return;
  }
  BoxData& d = Data();
  std::vector<BoxLanes> want = d.lanes;
  for (BoxLanes& bl : want) render::internal::TraceBoxLanesScalar(d.k, &bl);
  for (BoxLanes& bl : d.lanes) old::TraceBoxesAvx2(d.k, &bl);
  if (std::memcmp(want.data(), d.lanes.data(), want.size() * sizeof(BoxLanes)) != 0) {
    state.SkipWithError("the intrinsics give other values");
    return;
  }
  for (auto _ : state) {
    for (BoxLanes& bl : d.lanes) old::TraceBoxesAvx2(d.k, &bl);
    benchmark::DoNotOptimize(d.lanes.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * kBatches);
  state.SetLabel("avx2 intrinsics");
}
BENCHMARK(BM_TraceBoxLanesIntrinsics)->Unit(benchmark::kMicrosecond);
#endif

}  // namespace
}  // namespace stereodock::bench
