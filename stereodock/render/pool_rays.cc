// The pool seen along the reduced background rays of one row (PoolRow; docs/rendering.md
// "How it is fast", step 1): an arithmetic stage (exit of the pool box, hit point, merged-LED
// term) and a gather stage (textures, transmittance tables, water). Each stage has its scalar
// reference and its SSE2 and AVX2 kernels, doing the same operations in the same order (no
// FMA), so every path gives the same bytes. Rays that reach the water surface go to
// pool_surface.cc.
#include <algorithm>
#include <cmath>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "stereodock/render/avx2_math.h"
#include "stereodock/render/scene_impl.h"

namespace stereodock::render {

using internal::Dot;
using internal::HasAvx2;
using internal::Led;
using internal::M3;
using internal::kLutStep;

namespace {

// One reduced row of rays for the arithmetic stage: the rays in C (structure of arrays) and,
// per ray, what the stage writes: the distance to the pool's exit, the hit's depth below the
// surface, its texture coordinates and footprint, the merged LEDs' irradiance there and their
// distance, and the face hit (0..5 as in PoolExit; 4 is the water surface).
struct PoolRays {
  const float *dxc, *dyc, *dzc;
  float *exit_t, *hit_z, *tex_u, *tex_v, *footprint, *led_e, *led_dist;
  std::int32_t* face;
};

// The frame's constants of the arithmetic stage: the rotation C -> W and the camera in W, the
// pool box (half length, half width, depth), both LEDs merged into one (position, axis and
// power in W), the beam's 1/s_e and the texture footprint per metre of path.
struct PoolArithConsts {
  M3 R_WC;
  float ox, oy, oz, half_length, half_width, depth;
  float led_x, led_y, led_z, axis_x, axis_y, axis_z, led_power, beam_inv_se, footprint_scale;
};

// The arithmetic stage, scalar reference, for rays [j, n).
void PoolArithScalar(const PoolArithConsts& k, const PoolRays& r, int j, int n) {
  const M3& R = k.R_WC;
  const float ox = k.ox, oy = k.oy, oz = k.oz, hx = k.half_length, hy = k.half_width;
  for (; j < n; ++j) {
    const float cx = r.dxc[j], cy = r.dyc[j], cz = r.dzc[j];
    const float dx = R.r0.x * cx + R.r0.y * cy + R.r0.z * cz;
    const float dy = R.r1.x * cx + R.r1.y * cy + R.r1.z * cz;
    const float dz = R.r2.x * cx + R.r2.y * cy + R.r2.z * cz;
    const float tx = (dx >= 0.f ? hx - ox : -hx - ox) / dx;
    const float ty = (dy >= 0.f ? hy - oy : -hy - oy) / dy;
    const float tz = (dz >= 0.f ? k.depth - oz : -oz) / dz;
    const bool ym = ty <= tz;
    const float tyz = ym ? ty : tz;
    const bool xm = tx <= tyz;
    const float t = std::max(0.f, xm ? tx : tyz);
    r.face[j] = xm ? (dx >= 0.f ? 1 : 0) : (ym ? (dy >= 0.f ? 3 : 2) : (dz >= 0.f ? 5 : 4));
    const float px = ox + t * dx, py = oy + t * dy, pz = oz + t * dz;
    r.exit_t[j] = t;
    r.hit_z[j] = pz;
    r.tex_u[j] = xm ? py + hy : px + hx;
    r.tex_v[j] = (xm || ym) ? pz : py + hy;
    const float cosn = xm ? std::abs(dx) : (ym ? std::abs(dy) : std::abs(dz));
    r.footprint[j] = t * k.footprint_scale / std::max(cosn, 0.05f);
    const float vx = k.led_x - px, vy = k.led_y - py, vz = k.led_z - pz;
    const float d2 = vx * vx + vy * vy + vz * vz;
    const float dist = std::sqrt(d2);
    const float inv = 1.0f / dist;
    const float nd = xm ? (dx >= 0.f ? -vx : vx) : (ym ? (dy >= 0.f ? -vy : vy) : -vz);
    const float ndl = std::max(0.f, nd * inv);
    const float ca = -(vx * k.axis_x + vy * k.axis_y + vz * k.axis_z) * inv;
    const float g = std::max(0.f, 1.0f - (1.0f - ca) * k.beam_inv_se);
    r.led_e[j] = ndl * g * g * k.led_power / d2;
    r.led_dist[j] = dist;
  }
}

#if defined(__SSE2__)
inline __m128 Splat4(float v) { return _mm_set1_ps(v); }
// Per lane m ? x : y (m all ones or zero).
inline __m128 Sel4(__m128 m, __m128 x, __m128 y) { return _mm_or_ps(_mm_and_ps(m, x), _mm_andnot_ps(m, y)); }

// The arithmetic stage, 4 rays at a time (SSE2), from ray j on; returns the first ray left.
int PoolArithSse2(const PoolArithConsts& k, const PoolRays& r, int j, int n) {
  const M3& R = k.R_WC;
  const float ox = k.ox, oy = k.oy, oz = k.oz, hx = k.half_length, hy = k.half_width;
  const __m128 zero = _mm_setzero_ps(), one = Splat4(1.f), sign = Splat4(-0.f);
  const __m128 r00 = Splat4(R.r0.x), r01 = Splat4(R.r0.y), r02 = Splat4(R.r0.z);
  const __m128 r10 = Splat4(R.r1.x), r11 = Splat4(R.r1.y), r12 = Splat4(R.r1.z);
  const __m128 r20 = Splat4(R.r2.x), r21 = Splat4(R.r2.y), r22 = Splat4(R.r2.z);
  const __m128 vox = Splat4(ox), voy = Splat4(oy), voz = Splat4(oz), vhx = Splat4(hx), vhy = Splat4(hy);
  const __m128 nxp = Splat4(hx - ox), nxn = Splat4(-hx - ox), nyp = Splat4(hy - oy), nyn = Splat4(-hy - oy);
  const __m128 nzp = Splat4(k.depth - oz), nzn = Splat4(-oz);
  const __m128 vlx = Splat4(k.led_x), vly = Splat4(k.led_y), vlz = Splat4(k.led_z);
  const __m128 vax = Splat4(k.axis_x), vay = Splat4(k.axis_y), vaz = Splat4(k.axis_z);
  const __m128 vkb = Splat4(k.beam_inv_se), vP = Splat4(k.led_power), vfps = Splat4(k.footprint_scale);
  const __m128 cmin = Splat4(0.05f);
  for (; j + 4 <= n; j += 4) {
    const __m128 cx = _mm_loadu_ps(r.dxc + j), cy = _mm_loadu_ps(r.dyc + j), cz = _mm_loadu_ps(r.dzc + j);
    const __m128 dx = _mm_add_ps(_mm_add_ps(_mm_mul_ps(r00, cx), _mm_mul_ps(r01, cy)), _mm_mul_ps(r02, cz));
    const __m128 dy = _mm_add_ps(_mm_add_ps(_mm_mul_ps(r10, cx), _mm_mul_ps(r11, cy)), _mm_mul_ps(r12, cz));
    const __m128 dz = _mm_add_ps(_mm_add_ps(_mm_mul_ps(r20, cx), _mm_mul_ps(r21, cy)), _mm_mul_ps(r22, cz));
    const __m128 sx = _mm_cmpge_ps(dx, zero), sy = _mm_cmpge_ps(dy, zero), sz = _mm_cmpge_ps(dz, zero);
    const __m128 tx = _mm_div_ps(Sel4(sx, nxp, nxn), dx);
    const __m128 ty = _mm_div_ps(Sel4(sy, nyp, nyn), dy);
    const __m128 tz = _mm_div_ps(Sel4(sz, nzp, nzn), dz);
    const __m128 ym = _mm_cmple_ps(ty, tz);
    const __m128 tyz = Sel4(ym, ty, tz);
    const __m128 xm = _mm_cmple_ps(tx, tyz);
    const __m128 t = _mm_max_ps(zero, Sel4(xm, tx, tyz));
    const __m128 face = Sel4(xm, Sel4(sx, one, zero),
                             Sel4(ym, Sel4(sy, Splat4(3.f), Splat4(2.f)), Sel4(sz, Splat4(5.f), Splat4(4.f))));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(r.face + j), _mm_cvttps_epi32(face));
    const __m128 px = _mm_add_ps(vox, _mm_mul_ps(t, dx));
    const __m128 py = _mm_add_ps(voy, _mm_mul_ps(t, dy));
    const __m128 pz = _mm_add_ps(voz, _mm_mul_ps(t, dz));
    _mm_storeu_ps(r.exit_t + j, t);
    _mm_storeu_ps(r.hit_z + j, pz);
    _mm_storeu_ps(r.tex_u + j, Sel4(xm, _mm_add_ps(py, vhy), _mm_add_ps(px, vhx)));
    _mm_storeu_ps(r.tex_v + j, Sel4(_mm_or_ps(xm, ym), pz, _mm_add_ps(py, vhy)));
    const __m128 cosn = Sel4(xm, _mm_andnot_ps(sign, dx), Sel4(ym, _mm_andnot_ps(sign, dy), _mm_andnot_ps(sign, dz)));
    _mm_storeu_ps(r.footprint + j, _mm_div_ps(_mm_mul_ps(t, vfps), _mm_max_ps(cosn, cmin)));
    const __m128 vx = _mm_sub_ps(vlx, px), vy = _mm_sub_ps(vly, py), vz = _mm_sub_ps(vlz, pz);
    const __m128 d2 = _mm_add_ps(_mm_add_ps(_mm_mul_ps(vx, vx), _mm_mul_ps(vy, vy)), _mm_mul_ps(vz, vz));
    const __m128 dist = _mm_sqrt_ps(d2);
    const __m128 inv = _mm_div_ps(one, dist);
    const __m128 nxv = _mm_xor_ps(vx, _mm_and_ps(sx, sign)), nyv = _mm_xor_ps(vy, _mm_and_ps(sy, sign));
    const __m128 nd = Sel4(xm, nxv, Sel4(ym, nyv, _mm_xor_ps(vz, sign)));
    const __m128 ndl = _mm_max_ps(zero, _mm_mul_ps(nd, inv));
    const __m128 va = _mm_add_ps(_mm_add_ps(_mm_mul_ps(vx, vax), _mm_mul_ps(vy, vay)), _mm_mul_ps(vz, vaz));
    const __m128 ca = _mm_xor_ps(_mm_mul_ps(va, inv), sign);
    const __m128 g = _mm_max_ps(zero, _mm_sub_ps(one, _mm_mul_ps(_mm_sub_ps(one, ca), vkb)));
    _mm_storeu_ps(r.led_e + j, _mm_div_ps(_mm_mul_ps(_mm_mul_ps(ndl, _mm_mul_ps(g, g)), vP), d2));
    _mm_storeu_ps(r.led_dist + j, dist);
  }
  return j;
}
#endif

#if defined(__x86_64__) && defined(__GNUC__)
using internal::Sel8;
using internal::Splat8;
using internal::TransIndex8;

// The arithmetic stage, 8 rays at a time (AVX2); returns the first ray left.
STEREODOCK_AVX2 int PoolArithAvx2(const PoolArithConsts& k, const PoolRays& r, int n) {
  const M3& R = k.R_WC;
  const float ox = k.ox, oy = k.oy, oz = k.oz, hx = k.half_length, hy = k.half_width;
  const __m256 zero = _mm256_setzero_ps(), one = Splat8(1.f), sign = Splat8(-0.f);
  const __m256 r00 = Splat8(R.r0.x), r01 = Splat8(R.r0.y), r02 = Splat8(R.r0.z);
  const __m256 r10 = Splat8(R.r1.x), r11 = Splat8(R.r1.y), r12 = Splat8(R.r1.z);
  const __m256 r20 = Splat8(R.r2.x), r21 = Splat8(R.r2.y), r22 = Splat8(R.r2.z);
  const __m256 vox = Splat8(ox), voy = Splat8(oy), voz = Splat8(oz), vhx = Splat8(hx), vhy = Splat8(hy);
  const __m256 nxp = Splat8(hx - ox), nxn = Splat8(-hx - ox), nyp = Splat8(hy - oy), nyn = Splat8(-hy - oy);
  const __m256 nzp = Splat8(k.depth - oz), nzn = Splat8(-oz);
  const __m256 vlx = Splat8(k.led_x), vly = Splat8(k.led_y), vlz = Splat8(k.led_z);
  const __m256 vax = Splat8(k.axis_x), vay = Splat8(k.axis_y), vaz = Splat8(k.axis_z);
  const __m256 vkb = Splat8(k.beam_inv_se), vP = Splat8(k.led_power), vfps = Splat8(k.footprint_scale);
  const __m256 cmin = Splat8(0.05f);
  const __m256 f1 = one, f3 = Splat8(3.f), f2 = Splat8(2.f), f5 = Splat8(5.f), f4 = Splat8(4.f);
  int j = 0;
  for (; j + 8 <= n; j += 8) {
    const __m256 cx = _mm256_loadu_ps(r.dxc + j), cy = _mm256_loadu_ps(r.dyc + j), cz = _mm256_loadu_ps(r.dzc + j);
    const __m256 dx = _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(r00, cx), _mm256_mul_ps(r01, cy)), _mm256_mul_ps(r02, cz));
    const __m256 dy = _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(r10, cx), _mm256_mul_ps(r11, cy)), _mm256_mul_ps(r12, cz));
    const __m256 dz = _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(r20, cx), _mm256_mul_ps(r21, cy)), _mm256_mul_ps(r22, cz));
    const __m256 sx = _mm256_cmp_ps(dx, zero, _CMP_GE_OQ), sy = _mm256_cmp_ps(dy, zero, _CMP_GE_OQ),
                 sz = _mm256_cmp_ps(dz, zero, _CMP_GE_OQ);
    const __m256 tx = _mm256_div_ps(Sel8(sx, nxp, nxn), dx);
    const __m256 ty = _mm256_div_ps(Sel8(sy, nyp, nyn), dy);
    const __m256 tz = _mm256_div_ps(Sel8(sz, nzp, nzn), dz);
    const __m256 ym = _mm256_cmp_ps(ty, tz, _CMP_LE_OQ);
    const __m256 tyz = Sel8(ym, ty, tz);
    const __m256 xm = _mm256_cmp_ps(tx, tyz, _CMP_LE_OQ);
    const __m256 t = _mm256_max_ps(zero, Sel8(xm, tx, tyz));
    const __m256 face = Sel8(xm, Sel8(sx, f1, zero), Sel8(ym, Sel8(sy, f3, f2), Sel8(sz, f5, f4)));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(r.face + j), _mm256_cvttps_epi32(face));
    const __m256 px = _mm256_add_ps(vox, _mm256_mul_ps(t, dx));
    const __m256 py = _mm256_add_ps(voy, _mm256_mul_ps(t, dy));
    const __m256 pz = _mm256_add_ps(voz, _mm256_mul_ps(t, dz));
    _mm256_storeu_ps(r.exit_t + j, t);
    _mm256_storeu_ps(r.hit_z + j, pz);
    _mm256_storeu_ps(r.tex_u + j, Sel8(xm, _mm256_add_ps(py, vhy), _mm256_add_ps(px, vhx)));
    _mm256_storeu_ps(r.tex_v + j, Sel8(_mm256_or_ps(xm, ym), pz, _mm256_add_ps(py, vhy)));
    const __m256 cosn = Sel8(xm, _mm256_andnot_ps(sign, dx),
                             Sel8(ym, _mm256_andnot_ps(sign, dy), _mm256_andnot_ps(sign, dz)));
    _mm256_storeu_ps(r.footprint + j, _mm256_div_ps(_mm256_mul_ps(t, vfps), _mm256_max_ps(cosn, cmin)));
    const __m256 vx = _mm256_sub_ps(vlx, px), vy = _mm256_sub_ps(vly, py), vz = _mm256_sub_ps(vlz, pz);
    const __m256 d2 = _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(vx, vx), _mm256_mul_ps(vy, vy)), _mm256_mul_ps(vz, vz));
    const __m256 dist = _mm256_sqrt_ps(d2);
    const __m256 inv = _mm256_div_ps(one, dist);
    const __m256 nxv = _mm256_xor_ps(vx, _mm256_and_ps(sx, sign)), nyv = _mm256_xor_ps(vy, _mm256_and_ps(sy, sign));
    const __m256 nd = Sel8(xm, nxv, Sel8(ym, nyv, _mm256_xor_ps(vz, sign)));
    const __m256 ndl = _mm256_max_ps(zero, _mm256_mul_ps(nd, inv));
    const __m256 va = _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(vx, vax), _mm256_mul_ps(vy, vay)), _mm256_mul_ps(vz, vaz));
    const __m256 ca = _mm256_xor_ps(_mm256_mul_ps(va, inv), sign);
    const __m256 g = _mm256_max_ps(zero, _mm256_sub_ps(one, _mm256_mul_ps(_mm256_sub_ps(one, ca), vkb)));
    _mm256_storeu_ps(r.led_e + j, _mm256_div_ps(_mm256_mul_ps(_mm256_mul_ps(ndl, _mm256_mul_ps(g, g)), vP), d2));
    _mm256_storeu_ps(r.led_dist + j, dist);
  }
  return j;
}

// The pool textures as PoolIndexAvx2 reads them (Impl::tex_flat and the per (face, level)
// records), and the transmittance table's last index.
struct PoolTextureRecords {
  const std::int32_t* offset;   // per face · levels + level: offset of the level in tex_flat
  const std::int32_t* stride3;  // 3 × the level's stride
  const float *inv_texel, *max_u, *max_v;
  int levels, transmittance_last;
};

// What PoolIndexAvx2 writes per ray: the bilinear weights, the offsets in tex_flat of the
// texel rows (row 0 and the one below it) and the transmittance table offsets of the hit's
// depth, the LED distance and the path.
struct PoolIndexed {
  float *w00, *w10, *w01, *w11;
  std::int32_t *texel_row0, *texel_row1, *trans_depth, *trans_led, *trans_path;
};

// The index part of the gather stage, 8 rays at a time: texture level, texel offsets and
// bilinear weights, transmittance table offsets (the scalar arithmetic of the SSE gather
// loop, same operations, so the same values). The loads stay 4-wide per ray (AVX2 gathers
// of single channels were slower). Lanes of surface rays (face 4) are left unused.
STEREODOCK_AVX2 int PoolIndexAvx2(const PoolTextureRecords& g, const PoolRays& r, const PoolIndexed& out, int n) {
  const __m256 zero = _mm256_setzero_ps(), one = _mm256_set1_ps(1.f);
  const __m256 half = _mm256_set1_ps(0.5f), tscale = _mm256_set1_ps(1.0f / kLutStep);
  const __m256i izero = _mm256_setzero_si256(), lmax = _mm256_set1_epi32(g.levels - 1);
  const __m256i tlast = _mm256_set1_epi32(g.transmittance_last), four = _mm256_set1_epi32(4);
  const __m256i vlev = _mm256_set1_epi32(g.levels), three = _mm256_set1_epi32(3);
  int j = 0;
  for (; j + 8 <= n; j += 8) {
    __m256i face = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(r.face + j));
    face = _mm256_andnot_si256(_mm256_cmpeq_epi32(face, four), face);  // surface lanes: face 0
    const __m256i bits = _mm256_castps_si256(_mm256_loadu_ps(r.footprint + j));
    __m256i level = _mm256_sub_epi32(_mm256_and_si256(_mm256_srli_epi32(bits, 23), _mm256_set1_epi32(0xff)),
                                     _mm256_set1_epi32(127));
    level = _mm256_min_epi32(_mm256_max_epi32(level, izero), lmax);
    const __m256i rec = _mm256_add_epi32(_mm256_mullo_epi32(face, vlev), level);
    const __m256 inv = _mm256_i32gather_ps(g.inv_texel, rec, 4);
    const __m256 maxu = _mm256_i32gather_ps(g.max_u, rec, 4);
    const __m256 maxv = _mm256_i32gather_ps(g.max_v, rec, 4);
    const __m256i off = _mm256_i32gather_epi32(g.offset, rec, 4);
    const __m256i stride3 = _mm256_i32gather_epi32(g.stride3, rec, 4);
    // std::min(std::max(x, 0), m) = MINPS(m, MAXPS(0, x)) (the same operand on ties).
    const __m256 fu =
        _mm256_min_ps(maxu, _mm256_max_ps(zero, _mm256_sub_ps(_mm256_mul_ps(_mm256_loadu_ps(r.tex_u + j), inv), half)));
    const __m256 fv =
        _mm256_min_ps(maxv, _mm256_max_ps(zero, _mm256_sub_ps(_mm256_mul_ps(_mm256_loadu_ps(r.tex_v + j), inv), half)));
    const __m256i iu = _mm256_cvttps_epi32(fu), iv = _mm256_cvttps_epi32(fv);
    const __m256 a = _mm256_sub_ps(fu, _mm256_cvtepi32_ps(iu)), b = _mm256_sub_ps(fv, _mm256_cvtepi32_ps(iv));
    // p = off + 3 (iv · stride + iu) = off + iv · stride3 + 3 iu; q = p + stride3.
    const __m256i p = _mm256_add_epi32(_mm256_add_epi32(off, _mm256_mullo_epi32(iv, stride3)),
                                       _mm256_mullo_epi32(iu, three));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out.texel_row0 + j), p);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out.texel_row1 + j), _mm256_add_epi32(p, stride3));
    const __m256 oma = _mm256_sub_ps(one, a), omb = _mm256_sub_ps(one, b);
    _mm256_storeu_ps(out.w00 + j, _mm256_mul_ps(oma, omb));
    _mm256_storeu_ps(out.w10 + j, _mm256_mul_ps(a, omb));
    _mm256_storeu_ps(out.w01 + j, _mm256_mul_ps(oma, b));
    _mm256_storeu_ps(out.w11 + j, _mm256_mul_ps(a, b));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out.trans_depth + j),
                        TransIndex8(_mm256_max_ps(_mm256_loadu_ps(r.hit_z + j), zero), tscale, tlast));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out.trans_led + j),
                        TransIndex8(_mm256_loadu_ps(r.led_dist + j), tscale, tlast));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out.trans_path + j),
                        TransIndex8(_mm256_loadu_ps(r.exit_t + j), tscale, tlast));
  }
  return j;
}
#endif

#if defined(__SSE2__)
// The frame's constants of the SSE2 gather loops; loads and stores of 4 floats read/write one
// float past the 3 of a texel, table entry or output sample: the texture levels and the
// transmittance table carry a padding float, the caller's buffer one sample more.
struct PoolGatherSse2 {
  const float* table;  // the transmittance table, 3 floats an entry
  int table_last;
  __m128 v255, led_bgr, backscatter;
  bool veil;

  explicit PoolGatherSse2(const internal::CameraFrame& f)
      : table(&f.transmittance[0].x),
        table_last(f.transmittance_last),
        v255(_mm_set1_ps(255.f)),
        led_bgr(_mm_setr_ps(f.led_bgr.x, f.led_bgr.y, f.led_bgr.z, 0.f)),
        backscatter(_mm_setr_ps(f.backscatter.x, f.backscatter.y, f.backscatter.z, 0.f)),
        veil(f.led_veil > 0.f) {}
  // The table entry of distance d (CameraFrame::Trans).
  __m128 Trans(float d) const {
    int i = static_cast<int>(d * (1.0f / kLutStep));
    i = std::clamp(i, 0, table_last);
    return _mm_loadu_ps(table + 3 * static_cast<std::size_t>(i));
  }
  // The bilinear texel mean of the texel rows p, q with weights w.. (one texel 3 floats).
  static __m128 Bilinear(const float* p, const float* q, float w00, float w10, float w01, float w11) {
    return _mm_add_ps(_mm_add_ps(_mm_add_ps(_mm_mul_ps(_mm_set1_ps(w00), _mm_loadu_ps(p)),
                                            _mm_mul_ps(_mm_set1_ps(w10), _mm_loadu_ps(p + 3))),
                                 _mm_mul_ps(_mm_set1_ps(w01), _mm_loadu_ps(q))),
                      _mm_mul_ps(_mm_set1_ps(w11), _mm_loadu_ps(q + 3)));
  }
  // One ray's colour (B, G, R, -) from its albedo and transmittances (hit depth Tz, LED
  // distance Td, path Tt), the face's irradiance, the LED term and veil: the scalar loop's
  // operations in its order.
  __m128 Colour(__m128 albedo, __m128 Tz, __m128 Td, __m128 Tt, float pool_e, float led_e, float led_veil) const {
    const __m128 E = _mm_add_ps(_mm_mul_ps(Tz, _mm_set1_ps(pool_e)), _mm_mul_ps(_mm_mul_ps(led_bgr, Td), _mm_set1_ps(led_e)));
    const __m128 Lr = _mm_mul_ps(_mm_mul_ps(albedo, E), v255);
    __m128 B = backscatter;
    if (veil) B = _mm_add_ps(B, _mm_mul_ps(led_bgr, _mm_set1_ps(led_veil)));
    return _mm_add_ps(B, _mm_mul_ps(_mm_sub_ps(Lr, B), Tt));
  }
  // Vignetted, clamped to 255, stored (4 floats).
  void Store(__m128 c, float vig, float* out) const {
    c = _mm_mul_ps(c, _mm_set1_ps(vig));
    _mm_storeu_ps(out, _mm_min_ps(c, v255));
  }
};
#endif

PoolRays PoolRaysOf(const float* dxc, const float* dyc, const float* dzc, int n, Scratch* sc) {
  for (auto* v : {&sc->pool_exit_t, &sc->pool_hit_z, &sc->pool_tex_u, &sc->pool_tex_v, &sc->pool_footprint,
                  &sc->pool_led_e, &sc->pool_led_dist, &sc->pool_veil})
    v->resize(n);
  sc->pool_face.resize(n);
  return PoolRays{dxc,
                  dyc,
                  dzc,
                  sc->pool_exit_t.data(),
                  sc->pool_hit_z.data(),
                  sc->pool_tex_u.data(),
                  sc->pool_tex_v.data(),
                  sc->pool_footprint.data(),
                  sc->pool_led_e.data(),
                  sc->pool_led_dist.data(),
                  sc->pool_face.data()};
}

}  // namespace

void SceneRenderer::Impl::PoolRow(const CameraFrame& f, const float* dxc, const float* dyc,
                                  const float* dzc, const float* vig, int n, Scratch* sc,
                                  float* bgr) const {
  const PoolRays rays = PoolRaysOf(dxc, dyc, dzc, n, sc);
  const Led& led = f.n_leds == 2 ? f.led_mid : f.led[0];
  const PoolArithConsts k{f.R_WC,
                          f.o_W.x,
                          f.o_W.y,
                          f.o_W.z,
                          static_cast<float>(0.5 * world.pool.length_m),
                          static_cast<float>(0.5 * world.pool.width_m),
                          static_cast<float>(world.pool.depth_m),
                          led.pos_W.x,
                          led.pos_W.y,
                          led.pos_W.z,
                          led.axis_W.x,
                          led.axis_W.y,
                          led.axis_W.z,
                          f.n_leds > 0 ? static_cast<float>(f.n_leds) * f.led_power : 0.f,
                          beam_inv_se,
                          sample_angle_rad / tex.texel0_m};
  // Arithmetic stage: branch-free; eight rays at a time with AVX2 (when the CPU has it),
  // four with SSE, the rest scalar.
  int j = 0;
#if defined(__x86_64__) && defined(__GNUC__)
  if (HasAvx2() && !force_sse2) j = PoolArithAvx2(k, rays, n);
#endif
#if defined(__SSE2__)
  j = PoolArithSse2(k, rays, j, n);
#endif
  PoolArithScalar(k, rays, j, n);
  if (f.led_veil > 0.f) {
    for (j = 0; j < n; ++j) {
      const V3 d(dxc[j], dyc[j], dzc[j]);
      float b = 0.f;
      for (int i = 0; i < f.n_leds; ++i) b += Beam(d, f.led[i].axis_C);
      sc->pool_veil[j] = f.led_veil * 0.5f * b;
    }
  }
  // Gather stage: textures and transmittance tables.
  j = 0;
#if defined(__x86_64__) && defined(__GNUC__)
  if (HasAvx2() && !force_sse2) j = PoolGatherIndexed(f, dxc, dyc, dzc, vig, n, sc, bgr);
#endif
  PoolGather(f, dxc, dyc, dzc, vig, j, n, sc, bgr);
}

#if defined(__x86_64__) && defined(__GNUC__)
int SceneRenderer::Impl::PoolGatherIndexed(const CameraFrame& f, const float* dxc, const float* dyc,
                                           const float* dzc, const float* vig, int n, Scratch* sc,
                                           float* bgr) const {
  for (auto* v : {&sc->pool_w00, &sc->pool_w10, &sc->pool_w01, &sc->pool_w11}) v->resize(n);
  for (auto* v : {&sc->pool_texel_row0, &sc->pool_texel_row1, &sc->pool_trans_depth, &sc->pool_trans_led,
                  &sc->pool_trans_path})
    v->resize(n);
  const PoolRays rays{dxc, dyc, dzc, sc->pool_exit_t.data(), sc->pool_hit_z.data(), sc->pool_tex_u.data(),
                      sc->pool_tex_v.data(), sc->pool_footprint.data(), sc->pool_led_e.data(),
                      sc->pool_led_dist.data(), sc->pool_face.data()};
  const PoolTextureRecords records{tex_off.data(), tex_stride3.data(), tex_inv.data(), tex_maxu.data(),
                                   tex_maxv.data(), tex.levels, f.transmittance_last};
  const PoolIndexed ix{sc->pool_w00.data(),        sc->pool_w10.data(),         sc->pool_w01.data(),
                       sc->pool_w11.data(),        sc->pool_texel_row0.data(),  sc->pool_texel_row1.data(),
                       sc->pool_trans_depth.data(), sc->pool_trans_led.data(), sc->pool_trans_path.data()};
  const int m = PoolIndexAvx2(records, rays, ix, n);
  const PoolGatherSse2 k(f);
  const float* texels = tex_flat.data();
  sc->surface_rays.clear();
  for (int j = 0; j < m; ++j) {
    const int face = sc->pool_face[j];
    __m128 c;
    if (face == 4) {
      // Surface rays after the loop, 8 at a time; for now the 4-wide store below writes
      // the next sample's first float first, as for every other sample.
      sc->surface_rays.push_back(j);
      c = _mm_setzero_ps();
    } else {
      const __m128 albedo =
          PoolGatherSse2::Bilinear(texels + sc->pool_texel_row0[j], texels + sc->pool_texel_row1[j], sc->pool_w00[j],
                                   sc->pool_w10[j], sc->pool_w01[j], sc->pool_w11[j]);
      c = k.Colour(albedo, _mm_loadu_ps(k.table + sc->pool_trans_depth[j]),
                   _mm_loadu_ps(k.table + sc->pool_trans_led[j]), _mm_loadu_ps(k.table + sc->pool_trans_path[j]),
                   f.pool_irradiance[face], sc->pool_led_e[j], sc->pool_veil[j]);
    }
    k.Store(c, vig[j], bgr + 3 * j);
  }
  TracePoolRays(f, dxc, dyc, dzc, vig, sc->surface_rays.data(), static_cast<int>(sc->surface_rays.size()), bgr);
  return m;
}
#endif

void SceneRenderer::Impl::PoolGather(const CameraFrame& f, const float* dxc, const float* dyc, const float* dzc,
                                     const float* vig, int j, int n, Scratch* sc, float* bgr) const {
  const float* exit_t = sc->pool_exit_t.data();
  const float* hit_z = sc->pool_hit_z.data();
  const float* tex_u = sc->pool_tex_u.data();
  const float* tex_v = sc->pool_tex_v.data();
  const float* footprint = sc->pool_footprint.data();
  const float* led_e = sc->pool_led_e.data();
  const float* led_dist = sc->pool_led_dist.data();
  const float* veil = sc->pool_veil.data();
  const std::int32_t* face_of = sc->pool_face.data();
#if defined(__SSE2__)
  // SSE2: one ray's (B, G, R, -) in a register, the scalar loop's operations in its order.
  const PoolGatherSse2 k(f);
  for (; j < n; ++j) {
    const int face = face_of[j];
    __m128 c;
    if (face == 4) {
      const V3 cs = TracePool(f, V3(dxc[j], dyc[j], dzc[j]));
      c = _mm_setr_ps(cs.x, cs.y, cs.z, 0.f);
    } else {
      const int level = std::clamp(internal::FloorLog2(footprint[j]), 0, tex.levels - 1);
      const internal::TextureLevel& Lv = tex.face[face].levels[level];
      const float fu = std::min(std::max(tex_u[j] * Lv.inv_texel_m - 0.5f, 0.f), Lv.max_u);
      const float fv = std::min(std::max(tex_v[j] * Lv.inv_texel_m - 0.5f, 0.f), Lv.max_v);
      const int iu = static_cast<int>(fu), iv = static_cast<int>(fv);
      const float a = fu - iu, b = fv - iv;
      const float* p = &Lv.bgr[3 * (static_cast<std::size_t>(iv) * Lv.stride + iu)];
      const float* q = p + 3 * static_cast<std::size_t>(Lv.stride);
      const __m128 albedo = PoolGatherSse2::Bilinear(p, q, (1 - a) * (1 - b), a * (1 - b), (1 - a) * b, a * b);
      c = k.Colour(albedo, k.Trans(std::max(0.f, hit_z[j])), k.Trans(led_dist[j]), k.Trans(exit_t[j]),
                   f.pool_irradiance[face], led_e[j], veil[j]);
    }
    k.Store(c, vig[j], bgr + 3 * j);
  }
#else
  // The scalar reference.
  for (; j < n; ++j) {
    float* out = bgr + 3 * j;
    const int face = face_of[j];
    V3 c;
    if (face == 4) {
      c = TracePool(f, V3(dxc[j], dyc[j], dzc[j]));
    } else {
      const int level = std::clamp(internal::FloorLog2(footprint[j]), 0, tex.levels - 1);
      const V3 albedo = tex.face[face].Bilinear(tex_u[j], tex_v[j], level);
      const V3& Tz = f.Trans(std::max(0.f, hit_z[j]));
      const V3& Td = f.Trans(led_dist[j]);
      const V3& Tt = f.Trans(exit_t[j]);
      const V3 E = Tz * f.pool_irradiance[face] + f.led_bgr * Td * led_e[j];
      const V3 Lr = albedo * E * 255.f;
      V3 B = f.backscatter;
      if (f.led_veil > 0.f) B += f.led_bgr * veil[j];
      c = B + (Lr - B) * Tt;
    }
    c = c * vig[j];
    out[0] = std::min(c.x, 255.f);
    out[1] = std::min(c.y, 255.f);
    out[2] = std::min(c.z, 255.f);
  }
#endif
}

V3 SceneRenderer::Impl::ShadePoolFace(const CameraFrame& f, int face, const V3& p, float path,
                                      float cos_n) const {
  float u, v;
  internal::PoolFaceUv(world.pool, face, p, &u, &v);
  const float fp = path * sample_angle_rad / std::max(cos_n, 0.05f);
  const int level = std::clamp(internal::FloorLog2(fp / tex.texel0_m), 0, tex.levels - 1);
  const V3 albedo = tex.face[face].Bilinear(u, v, level);
  const V3& Tz = f.Trans(std::max(0.f, p.z));
  V3 E = Tz * f.pool_irradiance[face];
  const bool merged = f.n_leds == 2;
  for (int k = 0; k < (merged ? 1 : f.n_leds); ++k) {
    const Led& led = merged ? f.led_mid : f.led[k];
    const V3 vv = led.pos_W - p;
    const float d2 = Dot(vv, vv);
    const float dist = std::sqrt(d2);
    const V3 l = vv * (1.0f / dist);
    // Inward normal of the face: the component of l along it.
    float ndl;
    switch (face) {
      case 0: ndl = l.x; break;
      case 1: ndl = -l.x; break;
      case 2: ndl = l.y; break;
      case 3: ndl = -l.y; break;
      default: ndl = -l.z; break;  // floor (normal -z_W)
    }
    if (ndl <= 0.f) continue;
    const float beam = Beam(-l, led.axis_W);
    if (beam <= 0.f) continue;
    E += f.led_bgr * f.Trans(dist) * ((merged ? 2.f : 1.f) * f.led_power * beam * ndl / d2);
  }
  return albedo * E * 255.f;
}

}  // namespace stereodock::render
