// The pool seen along the reduced background rays of one row (PoolRow, docs/rendering.md
// "Pool"): an arithmetic stage (exit of the pool box, hit point, merged-LED term) and a gather
// stage (textures, transmittance tables, water); scalar reference, SSE2, and AVX2 kernels
// for both stages (the same operations in the same order). Rays that reach the water surface
// go to pool_surface.cc.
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



// The arithmetic stage of PoolRow (exit of the pool box, hit point, merged-LED term) for a
// run of rays, 8 at a time. The operations and their order are those of the SSE and
// scalar loops (no FMA: the same roundings, bit-identical results).
struct PoolArith {
  const float *dxc, *dyc, *dzc;
  float *T, *PZ, *U, *VV, *FP, *EL, *DI;
  std::int32_t* FA;
  M3 R;
  float ox, oy, oz, hx, hy, D, lx, ly, lz, ax, ay, az, P, kb, fps;
};

#if defined(__x86_64__) && defined(__GNUC__)
using internal::Sel8;
using internal::TransIndex8;

__attribute__((target("avx2"))) int PoolArithAvx2(const PoolArith& a, int n) {
#define sel Sel8
#define set _mm256_set1_ps
  const __m256 zero = _mm256_setzero_ps(), one = set(1.f), sign = set(-0.f);
  const M3& R = a.R;
  const __m256 r00 = set(R.r0.x), r01 = set(R.r0.y), r02 = set(R.r0.z);
  const __m256 r10 = set(R.r1.x), r11 = set(R.r1.y), r12 = set(R.r1.z);
  const __m256 r20 = set(R.r2.x), r21 = set(R.r2.y), r22 = set(R.r2.z);
  const __m256 vox = set(a.ox), voy = set(a.oy), voz = set(a.oz), vhx = set(a.hx), vhy = set(a.hy);
  const __m256 nxp = set(a.hx - a.ox), nxn = set(-a.hx - a.ox), nyp = set(a.hy - a.oy), nyn = set(-a.hy - a.oy);
  const __m256 nzp = set(a.D - a.oz), nzn = set(-a.oz);
  const __m256 vlx = set(a.lx), vly = set(a.ly), vlz = set(a.lz), vax = set(a.ax), vay = set(a.ay), vaz = set(a.az);
  const __m256 vkb = set(a.kb), vP = set(a.P), vfps = set(a.fps), cmin = set(0.05f);
  const __m256 f1 = one, f3 = set(3.f), f2 = set(2.f), f5 = set(5.f), f4 = set(4.f);
  int j = 0;
  for (; j + 8 <= n; j += 8) {
    const __m256 cx = _mm256_loadu_ps(a.dxc + j), cy = _mm256_loadu_ps(a.dyc + j), cz = _mm256_loadu_ps(a.dzc + j);
    const __m256 dx = _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(r00, cx), _mm256_mul_ps(r01, cy)), _mm256_mul_ps(r02, cz));
    const __m256 dy = _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(r10, cx), _mm256_mul_ps(r11, cy)), _mm256_mul_ps(r12, cz));
    const __m256 dz = _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(r20, cx), _mm256_mul_ps(r21, cy)), _mm256_mul_ps(r22, cz));
    const __m256 sx = _mm256_cmp_ps(dx, zero, _CMP_GE_OQ), sy = _mm256_cmp_ps(dy, zero, _CMP_GE_OQ),
                 sz = _mm256_cmp_ps(dz, zero, _CMP_GE_OQ);
    const __m256 tx = _mm256_div_ps(sel(sx, nxp, nxn), dx);
    const __m256 ty = _mm256_div_ps(sel(sy, nyp, nyn), dy);
    const __m256 tz = _mm256_div_ps(sel(sz, nzp, nzn), dz);
    const __m256 ym = _mm256_cmp_ps(ty, tz, _CMP_LE_OQ);
    const __m256 tyz = sel(ym, ty, tz);
    const __m256 xm = _mm256_cmp_ps(tx, tyz, _CMP_LE_OQ);
    const __m256 t = _mm256_max_ps(zero, sel(xm, tx, tyz));
    const __m256 face = sel(xm, sel(sx, f1, zero), sel(ym, sel(sy, f3, f2), sel(sz, f5, f4)));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(a.FA + j), _mm256_cvttps_epi32(face));
    const __m256 px = _mm256_add_ps(vox, _mm256_mul_ps(t, dx));
    const __m256 py = _mm256_add_ps(voy, _mm256_mul_ps(t, dy));
    const __m256 pz = _mm256_add_ps(voz, _mm256_mul_ps(t, dz));
    _mm256_storeu_ps(a.T + j, t);
    _mm256_storeu_ps(a.PZ + j, pz);
    _mm256_storeu_ps(a.U + j, sel(xm, _mm256_add_ps(py, vhy), _mm256_add_ps(px, vhx)));
    _mm256_storeu_ps(a.VV + j, sel(_mm256_or_ps(xm, ym), pz, _mm256_add_ps(py, vhy)));
    const __m256 cosn = sel(xm, _mm256_andnot_ps(sign, dx), sel(ym, _mm256_andnot_ps(sign, dy), _mm256_andnot_ps(sign, dz)));
    _mm256_storeu_ps(a.FP + j, _mm256_div_ps(_mm256_mul_ps(t, vfps), _mm256_max_ps(cosn, cmin)));
    const __m256 vx = _mm256_sub_ps(vlx, px), vy = _mm256_sub_ps(vly, py), vz = _mm256_sub_ps(vlz, pz);
    const __m256 d2 = _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(vx, vx), _mm256_mul_ps(vy, vy)), _mm256_mul_ps(vz, vz));
    const __m256 dist = _mm256_sqrt_ps(d2);
    const __m256 inv = _mm256_div_ps(one, dist);
    const __m256 nxv = _mm256_xor_ps(vx, _mm256_and_ps(sx, sign)), nyv = _mm256_xor_ps(vy, _mm256_and_ps(sy, sign));
    const __m256 nd = sel(xm, nxv, sel(ym, nyv, _mm256_xor_ps(vz, sign)));
    const __m256 ndl = _mm256_max_ps(zero, _mm256_mul_ps(nd, inv));
    const __m256 va = _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(vx, vax), _mm256_mul_ps(vy, vay)), _mm256_mul_ps(vz, vaz));
    const __m256 ca = _mm256_xor_ps(_mm256_mul_ps(va, inv), sign);
    const __m256 g = _mm256_max_ps(zero, _mm256_sub_ps(one, _mm256_mul_ps(_mm256_sub_ps(one, ca), vkb)));
    _mm256_storeu_ps(a.EL + j, _mm256_div_ps(_mm256_mul_ps(_mm256_mul_ps(ndl, _mm256_mul_ps(g, g)), vP), d2));
    _mm256_storeu_ps(a.DI + j, dist);
  }
#undef sel
#undef set
  return j;
}
#endif

// The index stage of PoolRow's gather, 8 rays at a time: texture level, texel offsets and
// bilinear weights, transmittance table offsets (the scalar arithmetic of the SSE gather
// loop, same operations, so the same values). The loads stay 4-wide per ray (AVX2 gathers
// of single channels were slower). Lanes of surface rays (face 4) are left unused.
struct PoolIndex {
  const std::int32_t* rec_off;   // per face · levels + level: offset of the level in tex_flat
  const std::int32_t* rec_stride3;
  const float *rec_inv, *rec_maxu, *rec_maxv;
  int levels, T_last;
  const float *FP, *U, *VV, *PZ, *DI, *T;
  const std::int32_t* FA;
  float *w00, *w10, *w01, *w11;
  std::int32_t *p, *q, *iz, *id, *it;
};

#if defined(__x86_64__) && defined(__GNUC__)
__attribute__((target("avx2"))) int PoolIndexAvx2(const PoolIndex& g, int n) {
  const __m256 zero = _mm256_setzero_ps(), one = _mm256_set1_ps(1.f);
  const __m256 half = _mm256_set1_ps(0.5f), tscale = _mm256_set1_ps(1.0f / kLutStep);
  const __m256i izero = _mm256_setzero_si256(), lmax = _mm256_set1_epi32(g.levels - 1);
  const __m256i tlast = _mm256_set1_epi32(g.T_last), four = _mm256_set1_epi32(4);
  const __m256i vlev = _mm256_set1_epi32(g.levels), three = _mm256_set1_epi32(3);
  int j = 0;
  for (; j + 8 <= n; j += 8) {
    __m256i face = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(g.FA + j));
    face = _mm256_andnot_si256(_mm256_cmpeq_epi32(face, four), face);  // surface lanes: face 0
    const __m256i bits = _mm256_castps_si256(_mm256_loadu_ps(g.FP + j));
    __m256i level = _mm256_sub_epi32(_mm256_and_si256(_mm256_srli_epi32(bits, 23), _mm256_set1_epi32(0xff)),
                                     _mm256_set1_epi32(127));
    level = _mm256_min_epi32(_mm256_max_epi32(level, izero), lmax);
    const __m256i rec = _mm256_add_epi32(_mm256_mullo_epi32(face, vlev), level);
    const __m256 inv = _mm256_i32gather_ps(g.rec_inv, rec, 4);
    const __m256 maxu = _mm256_i32gather_ps(g.rec_maxu, rec, 4);
    const __m256 maxv = _mm256_i32gather_ps(g.rec_maxv, rec, 4);
    const __m256i off = _mm256_i32gather_epi32(g.rec_off, rec, 4);
    const __m256i stride3 = _mm256_i32gather_epi32(g.rec_stride3, rec, 4);
    // std::min(std::max(x, 0), m) = MINPS(m, MAXPS(0, x)) (the same operand on ties).
    const __m256 fu = _mm256_min_ps(maxu, _mm256_max_ps(zero, _mm256_sub_ps(_mm256_mul_ps(_mm256_loadu_ps(g.U + j), inv), half)));
    const __m256 fv = _mm256_min_ps(maxv, _mm256_max_ps(zero, _mm256_sub_ps(_mm256_mul_ps(_mm256_loadu_ps(g.VV + j), inv), half)));
    const __m256i iu = _mm256_cvttps_epi32(fu), iv = _mm256_cvttps_epi32(fv);
    const __m256 a = _mm256_sub_ps(fu, _mm256_cvtepi32_ps(iu)), b = _mm256_sub_ps(fv, _mm256_cvtepi32_ps(iv));
    // p = off + 3 (iv · stride + iu) = off + iv · stride3 + 3 iu; q = p + stride3.
    const __m256i p = _mm256_add_epi32(_mm256_add_epi32(off, _mm256_mullo_epi32(iv, stride3)),
                                       _mm256_mullo_epi32(iu, three));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(g.p + j), p);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(g.q + j), _mm256_add_epi32(p, stride3));
    const __m256 oma = _mm256_sub_ps(one, a), omb = _mm256_sub_ps(one, b);
    _mm256_storeu_ps(g.w00 + j, _mm256_mul_ps(oma, omb));
    _mm256_storeu_ps(g.w10 + j, _mm256_mul_ps(a, omb));
    _mm256_storeu_ps(g.w01 + j, _mm256_mul_ps(oma, b));
    _mm256_storeu_ps(g.w11 + j, _mm256_mul_ps(a, b));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(g.iz + j),
                        TransIndex8(_mm256_max_ps(_mm256_loadu_ps(g.PZ + j), zero), tscale, tlast));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(g.id + j), TransIndex8(_mm256_loadu_ps(g.DI + j), tscale, tlast));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(g.it + j), TransIndex8(_mm256_loadu_ps(g.T + j), tscale, tlast));
  }
  return j;
}
#endif

}  // namespace

void SceneRenderer::Impl::PoolRow(const CameraFrame& f, const float* dxc, const float* dyc,
                                  const float* dzc, const float* vig, int n, Scratch* sc,
                                  float* bgr) const {
  for (auto* v : {&sc->r_t, &sc->r_pz, &sc->r_u, &sc->r_v, &sc->r_fp, &sc->r_eled, &sc->r_dist, &sc->r_veil})
    v->resize(n);
  sc->r_face.resize(n);
  float* __restrict T = sc->r_t.data();
  float* __restrict PZ = sc->r_pz.data();
  float* __restrict U = sc->r_u.data();
  float* __restrict VV = sc->r_v.data();
  float* __restrict FP = sc->r_fp.data();
  float* __restrict EL = sc->r_eled.data();
  float* __restrict DI = sc->r_dist.data();
  float* __restrict VE = sc->r_veil.data();
  std::int32_t* __restrict FA = sc->r_face.data();
  const M3& R = f.R_WC;
  const float ox = f.o_W.x, oy = f.o_W.y, oz = f.o_W.z;
  const float hx = static_cast<float>(0.5 * world.pool.length_m), hy = static_cast<float>(0.5 * world.pool.width_m);
  const float D = static_cast<float>(world.pool.depth_m);
  const bool led = f.n_leds > 0;
  const Led& L = f.n_leds == 2 ? f.led_mid : f.led[0];
  const float lx = L.pos_W.x, ly = L.pos_W.y, lz = L.pos_W.z;
  const float ax = L.axis_W.x, ay = L.axis_W.y, az = L.axis_W.z;
  const float P = led ? static_cast<float>(f.n_leds) * f.led_power : 0.f;
  const float kb = beam_inv_se;
  const float fps = fp_scale / tex.texel0_m;
  // Arithmetic stage: branch-free; eight rays at a time with AVX2 (when the CPU has it),
  // four with SSE, the rest scalar.
  int j = 0;
#if defined(__x86_64__) && defined(__GNUC__)
  if (HasAvx2() && !force_sse2) {
    const PoolArith pa{dxc, dyc, dzc, T, PZ, U, VV, FP, EL, DI, FA, R, ox, oy, oz, hx, hy, D,
                       lx, ly, lz, ax, ay, az, P, kb, fps};
    j = PoolArithAvx2(pa, n);
  }
#endif
#if defined(__SSE2__)
  {
    auto sel = [](__m128 m, __m128 x, __m128 y) { return _mm_or_ps(_mm_and_ps(m, x), _mm_andnot_ps(m, y)); };
    auto set = [](float v) { return _mm_set1_ps(v); };
    const __m128 zero = _mm_setzero_ps(), one = set(1.f), sign = set(-0.f);
    const __m128 r00 = set(R.r0.x), r01 = set(R.r0.y), r02 = set(R.r0.z);
    const __m128 r10 = set(R.r1.x), r11 = set(R.r1.y), r12 = set(R.r1.z);
    const __m128 r20 = set(R.r2.x), r21 = set(R.r2.y), r22 = set(R.r2.z);
    const __m128 vox = set(ox), voy = set(oy), voz = set(oz), vhx = set(hx), vhy = set(hy);
    const __m128 nxp = set(hx - ox), nxn = set(-hx - ox), nyp = set(hy - oy), nyn = set(-hy - oy);
    const __m128 nzp = set(D - oz), nzn = set(-oz);
    const __m128 vlx = set(lx), vly = set(ly), vlz = set(lz), vax = set(ax), vay = set(ay), vaz = set(az);
    const __m128 vkb = set(kb), vP = set(P), vfps = set(fps), cmin = set(0.05f);
    for (; j + 4 <= n; j += 4) {
      const __m128 cx = _mm_loadu_ps(dxc + j), cy = _mm_loadu_ps(dyc + j), cz = _mm_loadu_ps(dzc + j);
      const __m128 dx = _mm_add_ps(_mm_add_ps(_mm_mul_ps(r00, cx), _mm_mul_ps(r01, cy)), _mm_mul_ps(r02, cz));
      const __m128 dy = _mm_add_ps(_mm_add_ps(_mm_mul_ps(r10, cx), _mm_mul_ps(r11, cy)), _mm_mul_ps(r12, cz));
      const __m128 dz = _mm_add_ps(_mm_add_ps(_mm_mul_ps(r20, cx), _mm_mul_ps(r21, cy)), _mm_mul_ps(r22, cz));
      const __m128 sx = _mm_cmpge_ps(dx, zero), sy = _mm_cmpge_ps(dy, zero), sz = _mm_cmpge_ps(dz, zero);
      const __m128 tx = _mm_div_ps(sel(sx, nxp, nxn), dx);
      const __m128 ty = _mm_div_ps(sel(sy, nyp, nyn), dy);
      const __m128 tz = _mm_div_ps(sel(sz, nzp, nzn), dz);
      const __m128 ym = _mm_cmple_ps(ty, tz);
      const __m128 tyz = sel(ym, ty, tz);
      const __m128 xm = _mm_cmple_ps(tx, tyz);
      const __m128 t = _mm_max_ps(zero, sel(xm, tx, tyz));
      const __m128 face = sel(xm, sel(sx, one, zero), sel(ym, sel(sy, set(3.f), set(2.f)), sel(sz, set(5.f), set(4.f))));
      _mm_storeu_si128(reinterpret_cast<__m128i*>(FA + j), _mm_cvttps_epi32(face));
      const __m128 px = _mm_add_ps(vox, _mm_mul_ps(t, dx));
      const __m128 py = _mm_add_ps(voy, _mm_mul_ps(t, dy));
      const __m128 pz = _mm_add_ps(voz, _mm_mul_ps(t, dz));
      _mm_storeu_ps(T + j, t);
      _mm_storeu_ps(PZ + j, pz);
      _mm_storeu_ps(U + j, sel(xm, _mm_add_ps(py, vhy), _mm_add_ps(px, vhx)));
      _mm_storeu_ps(VV + j, sel(_mm_or_ps(xm, ym), pz, _mm_add_ps(py, vhy)));
      const __m128 cosn = sel(xm, _mm_andnot_ps(sign, dx), sel(ym, _mm_andnot_ps(sign, dy), _mm_andnot_ps(sign, dz)));
      _mm_storeu_ps(FP + j, _mm_div_ps(_mm_mul_ps(t, vfps), _mm_max_ps(cosn, cmin)));
      const __m128 vx = _mm_sub_ps(vlx, px), vy = _mm_sub_ps(vly, py), vz = _mm_sub_ps(vlz, pz);
      const __m128 d2 = _mm_add_ps(_mm_add_ps(_mm_mul_ps(vx, vx), _mm_mul_ps(vy, vy)), _mm_mul_ps(vz, vz));
      const __m128 dist = _mm_sqrt_ps(d2);
      const __m128 inv = _mm_div_ps(one, dist);
      const __m128 nxv = _mm_xor_ps(vx, _mm_and_ps(sx, sign)), nyv = _mm_xor_ps(vy, _mm_and_ps(sy, sign));
      const __m128 nd = sel(xm, nxv, sel(ym, nyv, _mm_xor_ps(vz, sign)));
      const __m128 ndl = _mm_max_ps(zero, _mm_mul_ps(nd, inv));
      const __m128 va = _mm_add_ps(_mm_add_ps(_mm_mul_ps(vx, vax), _mm_mul_ps(vy, vay)), _mm_mul_ps(vz, vaz));
      const __m128 ca = _mm_xor_ps(_mm_mul_ps(va, inv), sign);
      const __m128 g = _mm_max_ps(zero, _mm_sub_ps(one, _mm_mul_ps(_mm_sub_ps(one, ca), vkb)));
      _mm_storeu_ps(EL + j, _mm_div_ps(_mm_mul_ps(_mm_mul_ps(ndl, _mm_mul_ps(g, g)), vP), d2));
      _mm_storeu_ps(DI + j, dist);
    }
  }
#endif
  for (; j < n; ++j) {
    const float cx = dxc[j], cy = dyc[j], cz = dzc[j];
    const float dx = R.r0.x * cx + R.r0.y * cy + R.r0.z * cz;
    const float dy = R.r1.x * cx + R.r1.y * cy + R.r1.z * cz;
    const float dz = R.r2.x * cx + R.r2.y * cy + R.r2.z * cz;
    const float tx = (dx >= 0.f ? hx - ox : -hx - ox) / dx;
    const float ty = (dy >= 0.f ? hy - oy : -hy - oy) / dy;
    const float tz = (dz >= 0.f ? D - oz : -oz) / dz;
    const bool ym = ty <= tz;
    const float tyz = ym ? ty : tz;
    const bool xm = tx <= tyz;
    const float t = std::max(0.f, xm ? tx : tyz);
    FA[j] = xm ? (dx >= 0.f ? 1 : 0) : (ym ? (dy >= 0.f ? 3 : 2) : (dz >= 0.f ? 5 : 4));
    const float px = ox + t * dx, py = oy + t * dy, pz = oz + t * dz;
    T[j] = t;
    PZ[j] = pz;
    U[j] = xm ? py + hy : px + hx;
    VV[j] = (xm || ym) ? pz : py + hy;
    const float cosn = xm ? std::abs(dx) : (ym ? std::abs(dy) : std::abs(dz));
    FP[j] = t * fps / std::max(cosn, 0.05f);
    const float vx = lx - px, vy = ly - py, vz = lz - pz;
    const float d2 = vx * vx + vy * vy + vz * vz;
    const float dist = std::sqrt(d2);
    const float inv = 1.0f / dist;
    const float nd = xm ? (dx >= 0.f ? -vx : vx) : (ym ? (dy >= 0.f ? -vy : vy) : -vz);
    const float ndl = std::max(0.f, nd * inv);
    const float ca = -(vx * ax + vy * ay + vz * az) * inv;
    const float g = std::max(0.f, 1.0f - (1.0f - ca) * kb);
    EL[j] = ndl * g * g * P / d2;
    DI[j] = dist;
  }
  if (f.led_veil > 0.f) {
    for (j = 0; j < n; ++j) {
      const V3 d(dxc[j], dyc[j], dzc[j]);
      float b = 0.f;
      for (int k = 0; k < f.n_leds; ++k) b += Beam(d, f.led[k].axis_C);
      VE[j] = f.led_veil * 0.5f * b;
    }
  }
  // Gather stage: textures and transmittance tables.
#if defined(__SSE2__)
  {
    // One ray's (B, G, R, -) in a register: the same operations in the same order as the
    // scalar loop below (bit-identical). Loads and stores of 4 floats read/write one float
    // past the 3 of a texel, table entry or output sample: the texture levels and the
    // transmittance table carry a padding float, the caller's buffer one sample more.
    auto load3 = [](const float* p) { return _mm_loadu_ps(p); };
    const float* Tf = &f.T[0].x;
    const float tscale = 1.0f / kLutStep;
    auto trans = [&](float d) {
      int i = static_cast<int>(d * tscale);
      i = std::clamp(i, 0, f.T_last);
      return load3(Tf + 3 * static_cast<std::size_t>(i));
    };
    const __m128 v255 = _mm_set1_ps(255.f);
    const __m128 ledc = _mm_setr_ps(f.led_col.x, f.led_col.y, f.led_col.z, 0.f);
    const __m128 binf = _mm_setr_ps(f.binf.x, f.binf.y, f.binf.z, 0.f);
    const bool veil = f.led_veil > 0.f;
    j = 0;
#if defined(__x86_64__) && defined(__GNUC__)
    if (HasAvx2() && !force_sse2) {
      for (auto* v : {&sc->r_w00, &sc->r_w10, &sc->r_w01, &sc->r_w11}) v->resize(n);
      for (auto* v : {&sc->r_p, &sc->r_q, &sc->r_iz, &sc->r_id, &sc->r_it}) v->resize(n);
      const PoolIndex pi{tex_off.data(), tex_stride3.data(), tex_inv.data(), tex_maxu.data(),
                         tex_maxv.data(), tex.levels, f.T_last, FP, U, VV, PZ, DI, T, FA,
                         sc->r_w00.data(), sc->r_w10.data(), sc->r_w01.data(), sc->r_w11.data(),
                         sc->r_p.data(), sc->r_q.data(), sc->r_iz.data(), sc->r_id.data(), sc->r_it.data()};
      const int m = PoolIndexAvx2(pi, n);
      const float* tx = tex_flat.data();
      sc->surface_px.clear();
      for (; j < m; ++j) {
        float* out = bgr + 3 * j;
        const int face = FA[j];
        __m128 c;
        if (face == 4) {
          // Surface rays after the loop, 8 at a time; for now the 4-wide store below writes
          // the next sample's first float first, as for every other sample.
          sc->surface_px.push_back(j);
          c = _mm_setzero_ps();
        } else {
          const float* p = tx + sc->r_p[j];
          const float* q = tx + sc->r_q[j];
          const __m128 albedo = _mm_add_ps(
              _mm_add_ps(_mm_add_ps(_mm_mul_ps(_mm_set1_ps(sc->r_w00[j]), load3(p)),
                                    _mm_mul_ps(_mm_set1_ps(sc->r_w10[j]), load3(p + 3))),
                         _mm_mul_ps(_mm_set1_ps(sc->r_w01[j]), load3(q))),
              _mm_mul_ps(_mm_set1_ps(sc->r_w11[j]), load3(q + 3)));
          const __m128 Tz = load3(Tf + sc->r_iz[j]);
          const __m128 Td = load3(Tf + sc->r_id[j]);
          const __m128 Tt = load3(Tf + sc->r_it[j]);
          const __m128 E = _mm_add_ps(_mm_mul_ps(Tz, _mm_set1_ps(f.pool_E[face])),
                                      _mm_mul_ps(_mm_mul_ps(ledc, Td), _mm_set1_ps(EL[j])));
          const __m128 Lr = _mm_mul_ps(_mm_mul_ps(albedo, E), v255);
          __m128 B = binf;
          if (veil) B = _mm_add_ps(B, _mm_mul_ps(ledc, _mm_set1_ps(VE[j])));
          c = _mm_add_ps(B, _mm_mul_ps(_mm_sub_ps(Lr, B), Tt));
        }
        c = _mm_mul_ps(c, _mm_set1_ps(vig[j]));
        _mm_storeu_ps(out, _mm_min_ps(c, v255));
      }
      TracePoolRays(f, dxc, dyc, dzc, vig, sc->surface_px.data(), static_cast<int>(sc->surface_px.size()), bgr);
    }
#endif
    for (; j < n; ++j) {
      float* out = bgr + 3 * j;
      const int face = FA[j];
      __m128 c;
      if (face == 4) {
        const V3 cs = TracePool(f, V3(dxc[j], dyc[j], dzc[j]));
        c = _mm_setr_ps(cs.x, cs.y, cs.z, 0.f);
      } else {
        const int level = std::clamp(internal::FloorLog2(FP[j]), 0, tex.levels - 1);
        const internal::TextureLevel& Lv = tex.face[face].levels[level];
        const float fu = std::min(std::max(U[j] * Lv.inv_texel_m - 0.5f, 0.f), Lv.max_u);
        const float fv = std::min(std::max(VV[j] * Lv.inv_texel_m - 0.5f, 0.f), Lv.max_v);
        const int iu = static_cast<int>(fu), iv = static_cast<int>(fv);
        const float a = fu - iu, b = fv - iv;
        const float* p = &Lv.bgr[3 * (static_cast<std::size_t>(iv) * Lv.stride + iu)];
        const float* q = p + 3 * static_cast<std::size_t>(Lv.stride);
        const __m128 w00 = _mm_set1_ps((1 - a) * (1 - b)), w10 = _mm_set1_ps(a * (1 - b));
        const __m128 w01 = _mm_set1_ps((1 - a) * b), w11 = _mm_set1_ps(a * b);
        const __m128 albedo = _mm_add_ps(
            _mm_add_ps(_mm_add_ps(_mm_mul_ps(w00, load3(p)), _mm_mul_ps(w10, load3(p + 3))),
                       _mm_mul_ps(w01, load3(q))),
            _mm_mul_ps(w11, load3(q + 3)));
        const __m128 Tz = trans(std::max(0.f, PZ[j]));
        const __m128 Td = trans(DI[j]);
        const __m128 Tt = trans(T[j]);
        const __m128 E = _mm_add_ps(_mm_mul_ps(Tz, _mm_set1_ps(f.pool_E[face])),
                                    _mm_mul_ps(_mm_mul_ps(ledc, Td), _mm_set1_ps(EL[j])));
        const __m128 Lr = _mm_mul_ps(_mm_mul_ps(albedo, E), v255);
        __m128 B = binf;
        if (veil) B = _mm_add_ps(B, _mm_mul_ps(ledc, _mm_set1_ps(VE[j])));
        c = _mm_add_ps(B, _mm_mul_ps(_mm_sub_ps(Lr, B), Tt));
      }
      c = _mm_mul_ps(c, _mm_set1_ps(vig[j]));
      _mm_storeu_ps(out, _mm_min_ps(c, v255));
    }
    return;
  }
#endif
  for (j = 0; j < n; ++j) {
    float* out = bgr + 3 * j;
    const int face = FA[j];
    V3 c;
    if (face == 4) {
      c = TracePool(f, V3(dxc[j], dyc[j], dzc[j]));
    } else {
      const int level = std::clamp(internal::FloorLog2(FP[j]), 0, tex.levels - 1);
      const V3 albedo = tex.face[face].Bilinear(U[j], VV[j], level);
      const V3& Tz = f.Trans(std::max(0.f, PZ[j]));
      const V3& Td = f.Trans(DI[j]);
      const V3& Tt = f.Trans(T[j]);
      const V3 E = Tz * f.pool_E[face] + f.led_col * Td * EL[j];
      const V3 Lr = albedo * E * 255.f;
      V3 B = f.binf;
      if (f.led_veil > 0.f) B += f.led_col * VE[j];
      c = B + (Lr - B) * Tt;
    }
    c = c * vig[j];
    out[0] = std::min(c.x, 255.f);
    out[1] = std::min(c.y, 255.f);
    out[2] = std::min(c.z, 255.f);
  }
}

V3 SceneRenderer::Impl::ShadePoolFace(const CameraFrame& f, int face, const V3& p, float path,
                                      float cos_n) const {
  float u, v;
  internal::PoolFaceUv(world.pool, face, p, &u, &v);
  const float fp = path * fp_scale / std::max(cos_n, 0.05f);
  const int level = std::clamp(internal::FloorLog2(fp / tex.texel0_m), 0, tex.levels - 1);
  const V3 albedo = tex.face[face].Bilinear(u, v, level);
  const V3& Tz = f.Trans(std::max(0.f, p.z));
  V3 E = Tz * f.pool_E[face];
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
    E += f.led_col * f.Trans(dist) * ((merged ? 2.f : 1.f) * f.led_power * beam * ndl / d2);
  }
  return albedo * E * 255.f;
}

}  // namespace stereodock::render
