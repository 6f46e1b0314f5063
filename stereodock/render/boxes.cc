// The docking block (with its hole) and the mounting plate, boxes in M: the nearest hit
// along a ray (TraceBoxes, and its 8-lane AVX2 kernel TraceBoxesAvx2 for the rays that miss
// the hole) and, with shadows on, the lights' visible fractions on them.
#include <algorithm>
#include <cmath>

#include "stereodock/render/scene_impl.h"
#include "stereodock/render/scene_lanes.h"

namespace stereodock::render {

using geometry::Vec3;
using internal::BoxConsts;
using internal::BoxLanes;
using internal::Dot;
using internal::M3;
using internal::ToV3;
using internal::kIdBlock;
using internal::kIdHole;
using internal::kIdPlate;
using internal::kNoHit;

void SceneRenderer::Impl::TraceBoxes(const CameraFrame& f, const V3& d_C, unsigned bits,
                                     BoxHit* hit) const {
  const V3 d = f.R_MC * d_C;
  const V3 inv(1.f / d.x, 1.f / d.y, 1.f / d.z);
  if (bits & 1u) {
    int face = 0;
    const float t = internal::IntersectBox(f.o_M, inv, block.lo, block.hi, &face);
    if (t < hit->t) {
      const V3 q = f.o_M + d * t;
      const float qy = q.y - hole_y, qz = q.z - hole_z;
      if (face == 0 && qy * qy + qz * qz < hole_r * hole_r) {
        // Into the hole: its wall (ray leaving the cylinder) or its bottom.
        const float a = d.y * d.y + d.z * d.z;
        float tw = kNoHit;
        if (a > 1e-12f) {
          const float b = qy * d.y + qz * d.z, c = qy * qy + qz * qz - hole_r * hole_r;
          tw = (-b + std::sqrt(std::max(0.f, b * b - a * c))) / a;
        }
        const float tb = d.x > 1e-6f ? hole_depth / d.x : kNoHit;
        const float ts = std::min(tw, tb);
        const V3 p = q + d * ts;
        V3 n_M;
        if (tw < tb) n_M = V3(0.f, -(p.y - hole_y) / hole_r, -(p.z - hole_z) / hole_r);
        else n_M = V3(-1.f, 0.f, 0.f);
        const float inside = p.x - face_x;
        hit->t = t + ts;
        hit->n_C = f.R_CM * n_M;
        hit->albedo = ToV3(options.look.hole_bgr);
        hit->id = kIdHole;
        // Ambient reaches the inside only through the entrance.
        hit->ao = 0.6f * std::exp(-inside / hole_r);
        hit->in_hole = true;
      } else {
        hit->t = t;
        hit->n_C = f.R_CM * internal::BoxFaceNormal(face);
        hit->albedo = block.albedo;
        hit->id = static_cast<std::uint8_t>(kIdBlock + face);
        hit->ao = 1.f;
        hit->in_hole = false;
      }
    }
  }
  if (bits & 2u) {
    int face = 0;
    const float t = internal::IntersectBox(f.o_M, inv, plate.lo, plate.hi, &face);
    if (t < hit->t) {
      hit->t = t;
      hit->n_C = f.R_CM * internal::BoxFaceNormal(face);
      hit->albedo = plate.albedo;
      hit->id = static_cast<std::uint8_t>(kIdPlate + face);
      hit->ao = 1.f;
      hit->in_hole = false;
    }
  }
}

LightVis SceneRenderer::Impl::BoxLightVis(const CameraFrame& f, const V3& p_C, const V3& n_C) const {
  LightVis v;
  const V3 q = f.o_M + f.R_MC * p_C;
  const Vec3 p_M(q.x, q.y, q.z);
  if (f.sky > 0.f && Dot(n_C, f.sky_C) > 0.f)
    v.sky = static_cast<float>(marker_shadows.Visibility(p_M, f.sky_M, sky_alpha_rad, HUGE_VAL));
  for (int k = 0; k < f.n_leds; ++k) {
    const Vec3 to = f.led_M[k] - p_M;
    const double dist = to.norm();
    if (!(dist > 0.0) || Dot(n_C, f.led[k].pos_C - p_C) <= 0.f) continue;
    v.led[k] = static_cast<float>(
        marker_shadows.Visibility(p_M, to / dist, std::atan(options.shadows.led_radius_m / dist), dist));
  }
  return v;
}

namespace internal {

#if defined(__x86_64__) && defined(__GNUC__)
// internal::IntersectBox for 8 rays: entry t (kNoHit when missed) and face (as floats 0..5).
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

// TraceBoxes for the lanes of `bl` (same operations): the nearest box among each lane's bits.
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
  // The hole: entering the block's face 0 within the hole's radius.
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
#endif

}  // namespace internal

}  // namespace stereodock::render
