// Pool rays that reach the water surface from below (TracePool, docs/rendering.md "Scene"):
// Snell's window with the sky inside the critical angle, the total internal reflection of the
// pool outside it, Schlick-Fresnel between, ripples tilting the normal. The scalar code
// (TracePool, PoolExit) and its AVX2 kernels for 8 surface rays at a time (TracePoolRays:
// SurfaceExitAvx2, SurfaceReflectAvx2, SurfaceShadeAvx2, with the ripple map and the
// reflected leg's texture read per lane in between).
#include <algorithm>
#include <cmath>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "stereodock/render/scene_impl.h"
#include "stereodock/render/scene_lanes.h"

namespace stereodock::render {

using internal::Dot;
using internal::Led;
using internal::M3;
using internal::Normalized;
using internal::kNoHit;
using internal::kWaterIor;

namespace {

// Rays that leave the pool through the water surface (TracePool's face 4), 8 at a time:
// per lane the ray in C; the stages below fill in the rest. Between the vector stages the
// ripple map and the reflected leg's texture are read per lane, as TracePool reads them.
struct SurfaceLanes {
  alignas(32) float cx[8], cy[8], cz[8];   // ray in C
  alignas(32) float dx[8], dy[8], dz[8];   // ray in W
  alignas(32) float t[8], px[8], py[8], pz[8];
  alignas(32) std::int32_t face[8];
  alignas(32) float r0[8], r1[8], r2[8];   // ripple: slope x, slope y, brightness
  alignas(32) float R[8], t2[8], qx[8], qy[8], qz[8], path[8], cosn[8];  // reflected leg
  alignas(32) std::int32_t face2[8];
  alignas(32) float ab[8], ag[8], ar[8], pool_e[8];  // its albedo and face irradiance
  alignas(32) float ob[8], og[8], orr[8];            // TracePool's colour
};

// The pool box and the frame's lights, for the surface stages.
struct SurfaceConsts {
  const CameraFrame* f;
  V3 hi;  // half length, half width, 0
  float depth, beam_inv_se;
};


#if defined(__x86_64__) && defined(__GNUC__)
using internal::Dot8;
using internal::Max0;
using internal::Sel8;
using internal::Splat8;
using internal::Trans8;
using internal::Beam8;
using internal::WaterVeil8;

// PoolExit for 8 rays o + t d: t and face (0..5).
STEREODOCK_AVX2 inline __m256 PoolExit8(__m256 ox, __m256 oy, __m256 oz, __m256 dx, __m256 dy, __m256 dz,
                                       const V3& hi, float depth, bool skip_top, __m256i* face) {
  const __m256 eps = Splat8(1e-12f), neps = Splat8(-1e-12f), nohit = Splat8(kNoHit), zero = _mm256_setzero_ps();
  const __m256 tx = Sel8(_mm256_cmp_ps(dx, eps, _CMP_GT_OQ), _mm256_div_ps(_mm256_sub_ps(Splat8(hi.x), ox), dx),
                         Sel8(_mm256_cmp_ps(dx, neps, _CMP_LT_OQ), _mm256_div_ps(_mm256_sub_ps(Splat8(-hi.x), ox), dx), nohit));
  const __m256 ty = Sel8(_mm256_cmp_ps(dy, eps, _CMP_GT_OQ), _mm256_div_ps(_mm256_sub_ps(Splat8(hi.y), oy), dy),
                         Sel8(_mm256_cmp_ps(dy, neps, _CMP_LT_OQ), _mm256_div_ps(_mm256_sub_ps(Splat8(-hi.y), oy), dy), nohit));
  const __m256 down = _mm256_div_ps(_mm256_sub_ps(Splat8(depth), oz), dz);
  const __m256 up = skip_top ? nohit : Sel8(_mm256_cmp_ps(dz, neps, _CMP_LT_OQ),
                                            _mm256_div_ps(_mm256_xor_ps(oz, Splat8(-0.f)), dz), nohit);
  __m256 tz = Sel8(_mm256_cmp_ps(dz, eps, _CMP_GT_OQ), down, up);
  tz = Sel8(_mm256_cmp_ps(tz, zero, _CMP_GT_OQ), tz, nohit);
  __m256 t = tx;
  __m256 fc = Sel8(_mm256_cmp_ps(dx, zero, _CMP_GT_OQ), Splat8(1.f), zero);
  const __m256 my = _mm256_cmp_ps(ty, t, _CMP_LT_OQ);
  t = Sel8(my, ty, t);
  fc = Sel8(my, Sel8(_mm256_cmp_ps(dy, zero, _CMP_GT_OQ), Splat8(3.f), Splat8(2.f)), fc);
  const __m256 mz = _mm256_cmp_ps(tz, t, _CMP_LT_OQ);
  t = Sel8(mz, tz, t);
  fc = Sel8(mz, Sel8(_mm256_cmp_ps(dz, zero, _CMP_GT_OQ), Splat8(5.f), Splat8(4.f)), fc);
  *face = _mm256_cvttps_epi32(fc);
  // std::max(t, 0.f): (t < 0) ? 0 : t.
  return Sel8(_mm256_cmp_ps(t, zero, _CMP_LT_OQ), zero, t);
}

// TracePool up to the ripple: the ray in W, its exit from the pool box and the exit point.
STEREODOCK_AVX2 void SurfaceExitAvx2(const SurfaceConsts& k, SurfaceLanes* s) {
  const CameraFrame& f = *k.f;
  const M3& R = f.R_WC;
  const __m256 cx = _mm256_load_ps(s->cx), cy = _mm256_load_ps(s->cy), cz = _mm256_load_ps(s->cz);
  const __m256 dx = Dot8(Splat8(R.r0.x), Splat8(R.r0.y), Splat8(R.r0.z), cx, cy, cz);
  const __m256 dy = Dot8(Splat8(R.r1.x), Splat8(R.r1.y), Splat8(R.r1.z), cx, cy, cz);
  const __m256 dz = Dot8(Splat8(R.r2.x), Splat8(R.r2.y), Splat8(R.r2.z), cx, cy, cz);
  const __m256 ox = Splat8(f.o_W.x), oy = Splat8(f.o_W.y), oz = Splat8(f.o_W.z);
  __m256i face;
  const __m256 t = PoolExit8(ox, oy, oz, dx, dy, dz, k.hi, k.depth, false, &face);
  _mm256_store_ps(s->dx, dx);
  _mm256_store_ps(s->dy, dy);
  _mm256_store_ps(s->dz, dz);
  _mm256_store_ps(s->t, t);
  _mm256_store_si256(reinterpret_cast<__m256i*>(s->face), face);
  _mm256_store_ps(s->px, _mm256_add_ps(ox, _mm256_mul_ps(dx, t)));
  _mm256_store_ps(s->py, _mm256_add_ps(oy, _mm256_mul_ps(dy, t)));
  _mm256_store_ps(s->pz, _mm256_add_ps(oz, _mm256_mul_ps(dz, t)));
}

// TracePool's surface branch from the ripple to the reflected leg's end: Fresnel R, the
// reflected ray, its exit from the pool (surface skipped), the exit point, path and cosine.
STEREODOCK_AVX2 void SurfaceReflectAvx2(const SurfaceConsts& k, SurfaceLanes* s) {
  const __m256 one = Splat8(1.f);
  const __m256 dx = _mm256_load_ps(s->dx), dy = _mm256_load_ps(s->dy), dz = _mm256_load_ps(s->dz);
  const __m256 n0 = _mm256_load_ps(s->r0), n1 = _mm256_load_ps(s->r1);
  const __m256 ninv = _mm256_div_ps(one, _mm256_sqrt_ps(Dot8(n0, n1, one, n0, n1, one)));
  const __m256 nx = _mm256_mul_ps(n0, ninv), ny = _mm256_mul_ps(n1, ninv), nz = _mm256_mul_ps(one, ninv);
  const __m256 ci = _mm256_xor_ps(Dot8(dx, dy, dz, nx, ny, nz), Splat8(-0.f));
  const __m256 s2t = _mm256_mul_ps(Splat8(kWaterIor * kWaterIor), Max0(_mm256_sub_ps(one, _mm256_mul_ps(ci, ci))));
  const __m256 m = _mm256_sub_ps(one, _mm256_sqrt_ps(_mm256_sub_ps(one, s2t)));
  const float r0 = 0.02f;
  // r0 + (1 - r0) * m * m * m * m * m, multiplied left to right.
  __m256 fm = _mm256_mul_ps(Splat8(1.f - r0), m);
  for (int i = 0; i < 4; ++i) fm = _mm256_mul_ps(fm, m);
  const __m256 Rf = Sel8(_mm256_cmp_ps(s2t, one, _CMP_LT_OQ), _mm256_add_ps(Splat8(r0), fm), one);
  const __m256 ci2 = _mm256_mul_ps(Splat8(2.f), ci);
  const __m256 rx0 = _mm256_add_ps(dx, _mm256_mul_ps(nx, ci2));
  const __m256 ry0 = _mm256_add_ps(dy, _mm256_mul_ps(ny, ci2));
  __m256 rz0 = _mm256_add_ps(dz, _mm256_mul_ps(nz, ci2));
  // std::max(rd.z, 0.02f): (rd.z < 0.02) ? 0.02 : rd.z.
  rz0 = Sel8(_mm256_cmp_ps(rz0, Splat8(0.02f), _CMP_LT_OQ), Splat8(0.02f), rz0);
  const __m256 rinv = _mm256_div_ps(one, _mm256_sqrt_ps(Dot8(rx0, ry0, rz0, rx0, ry0, rz0)));
  const __m256 rx = _mm256_mul_ps(rx0, rinv), ry = _mm256_mul_ps(ry0, rinv), rz = _mm256_mul_ps(rz0, rinv);
  const __m256 px = _mm256_load_ps(s->px), py = _mm256_load_ps(s->py), pz = _mm256_load_ps(s->pz);
  __m256i face2;
  const __m256 t2 = PoolExit8(px, py, pz, rx, ry, rz, k.hi, k.depth, true, &face2);
  _mm256_store_ps(s->R, Rf);
  _mm256_store_ps(s->t2, t2);
  _mm256_store_si256(reinterpret_cast<__m256i*>(s->face2), face2);
  _mm256_store_ps(s->qx, _mm256_add_ps(px, _mm256_mul_ps(rx, t2)));
  _mm256_store_ps(s->qy, _mm256_add_ps(py, _mm256_mul_ps(ry, t2)));
  _mm256_store_ps(s->qz, _mm256_add_ps(pz, _mm256_mul_ps(rz, t2)));
  _mm256_store_ps(s->path, _mm256_add_ps(_mm256_load_ps(s->t), t2));
  // cos_face(rd, face2) = |rd.x| (faces 0, 1), |rd.y| (2, 3), |rd.z| (4, 5).
  const __m256i f2 = face2;
  const __m256 is_x = _mm256_castsi256_ps(_mm256_cmpgt_epi32(_mm256_set1_epi32(2), f2));
  const __m256 is_y = _mm256_castsi256_ps(_mm256_cmpgt_epi32(_mm256_set1_epi32(4), f2));
  const __m256 sign = Splat8(-0.f);
  _mm256_store_ps(s->cosn, _mm256_andnot_ps(sign, Sel8(is_x, rx, Sel8(is_y, ry, rz))));
}

// The rest of TracePool: ShadePoolFace's light on the reflected leg's end (albedo and face
// irradiance per lane), the water along that leg, Fresnel with the sky, the water to the camera.
STEREODOCK_AVX2 void SurfaceShadeAvx2(const SurfaceConsts& k, SurfaceLanes* s) {
  const CameraFrame& f = *k.f;
  const __m256 zero = _mm256_setzero_ps(), one = Splat8(1.f);
  const __m256i tlast = _mm256_set1_epi32(f.transmittance_last);
  const float* Tf = &f.transmittance[0].x;
  const __m256 qx = _mm256_load_ps(s->qx), qy = _mm256_load_ps(s->qy), qz = _mm256_load_ps(s->qz);
  __m256 tzb, tzg, tzr;
  Trans8(Tf, Max0(qz), tlast, &tzb, &tzg, &tzr);
  const __m256 pe = _mm256_load_ps(s->pool_e);
  __m256 eb = _mm256_mul_ps(tzb, pe), eg = _mm256_mul_ps(tzg, pe), er = _mm256_mul_ps(tzr, pe);
  const bool merged = f.n_leds == 2;
  const __m256i face = _mm256_load_si256(reinterpret_cast<const __m256i*>(s->face2));
  const __m256 lcb = Splat8(f.led_bgr.x), lcg = Splat8(f.led_bgr.y), lcr = Splat8(f.led_bgr.z);
  const __m256 sign = Splat8(-0.f);
  for (int i = 0; i < (merged ? 1 : f.n_leds); ++i) {
    const Led& led = merged ? f.led_mid : f.led[i];
    const __m256 vx = _mm256_sub_ps(Splat8(led.pos_W.x), qx), vy = _mm256_sub_ps(Splat8(led.pos_W.y), qy),
                 vz = _mm256_sub_ps(Splat8(led.pos_W.z), qz);
    const __m256 d2 = Dot8(vx, vy, vz, vx, vy, vz);
    const __m256 dist = _mm256_sqrt_ps(d2);
    const __m256 inv = _mm256_div_ps(one, dist);
    const __m256 lx = _mm256_mul_ps(vx, inv), ly = _mm256_mul_ps(vy, inv), lz = _mm256_mul_ps(vz, inv);
    // The inward normal's component: faces 0 l.x, 1 -l.x, 2 l.y, 3 -l.y, else -l.z.
    const __m256 is0 = _mm256_castsi256_ps(_mm256_cmpeq_epi32(face, _mm256_set1_epi32(0)));
    const __m256 is1 = _mm256_castsi256_ps(_mm256_cmpeq_epi32(face, _mm256_set1_epi32(1)));
    const __m256 is2 = _mm256_castsi256_ps(_mm256_cmpeq_epi32(face, _mm256_set1_epi32(2)));
    const __m256 is3 = _mm256_castsi256_ps(_mm256_cmpeq_epi32(face, _mm256_set1_epi32(3)));
    const __m256 ndl = Sel8(is0, lx, Sel8(is1, _mm256_xor_ps(lx, sign),
                       Sel8(is2, ly, Sel8(is3, _mm256_xor_ps(ly, sign), _mm256_xor_ps(lz, sign)))));
    const __m256 bm = Beam8(_mm256_xor_ps(lx, sign), _mm256_xor_ps(ly, sign), _mm256_xor_ps(lz, sign), led.axis_W,
                            k.beam_inv_se);
    const __m256 ok = _mm256_and_ps(_mm256_cmp_ps(ndl, zero, _CMP_NLE_UQ), _mm256_cmp_ps(bm, zero, _CMP_NLE_UQ));
    __m256 tb, tg, tr;
    Trans8(Tf, dist, tlast, &tb, &tg, &tr);
    const __m256 w = _mm256_div_ps(_mm256_mul_ps(_mm256_mul_ps(Splat8((merged ? 2.f : 1.f) * f.led_power), bm), ndl), d2);
    eb = _mm256_add_ps(eb, _mm256_and_ps(ok, _mm256_mul_ps(_mm256_mul_ps(lcb, tb), w)));
    eg = _mm256_add_ps(eg, _mm256_and_ps(ok, _mm256_mul_ps(_mm256_mul_ps(lcg, tg), w)));
    er = _mm256_add_ps(er, _mm256_and_ps(ok, _mm256_mul_ps(_mm256_mul_ps(lcr, tr), w)));
  }
  const __m256 v255 = Splat8(255.f);
  const __m256 Lb = _mm256_mul_ps(_mm256_mul_ps(_mm256_load_ps(s->ab), eb), v255);
  const __m256 Lg = _mm256_mul_ps(_mm256_mul_ps(_mm256_load_ps(s->ag), eg), v255);
  const __m256 Lr = _mm256_mul_ps(_mm256_mul_ps(_mm256_load_ps(s->ar), er), v255);
  // Water (the same B for both legs: it depends on the camera ray only).
  const __m256 cx = _mm256_load_ps(s->cx), cy = _mm256_load_ps(s->cy), cz = _mm256_load_ps(s->cz);
  __m256 Bb, Bg, Br;
  WaterVeil8(f, cx, cy, cz, k.beam_inv_se, &Bb, &Bg, &Br);
  __m256 ttb, ttg, ttr;
  Trans8(Tf, _mm256_load_ps(s->t2), tlast, &ttb, &ttg, &ttr);
  const __m256 fb = _mm256_add_ps(Bb, _mm256_mul_ps(_mm256_sub_ps(Lb, Bb), ttb));
  const __m256 fg = _mm256_add_ps(Bg, _mm256_mul_ps(_mm256_sub_ps(Lg, Bg), ttg));
  const __m256 fr = _mm256_add_ps(Br, _mm256_mul_ps(_mm256_sub_ps(Lr, Br), ttr));
  const V3 sky = V3(1.0f, 0.98f, 0.94f) * (f.sky_radiance * 255.f);
  const __m256 R = _mm256_load_ps(s->R), omr = _mm256_sub_ps(one, R), bright = _mm256_load_ps(s->r2);
  const __m256 Lsb = _mm256_mul_ps(_mm256_add_ps(_mm256_mul_ps(fb, R), _mm256_mul_ps(Splat8(sky.x), omr)), bright);
  const __m256 Lsg = _mm256_mul_ps(_mm256_add_ps(_mm256_mul_ps(fg, R), _mm256_mul_ps(Splat8(sky.y), omr)), bright);
  const __m256 Lsr = _mm256_mul_ps(_mm256_add_ps(_mm256_mul_ps(fr, R), _mm256_mul_ps(Splat8(sky.z), omr)), bright);
  Trans8(Tf, _mm256_load_ps(s->t), tlast, &ttb, &ttg, &ttr);
  _mm256_store_ps(s->ob, _mm256_add_ps(Bb, _mm256_mul_ps(_mm256_sub_ps(Lsb, Bb), ttb)));
  _mm256_store_ps(s->og, _mm256_add_ps(Bg, _mm256_mul_ps(_mm256_sub_ps(Lsg, Bg), ttg)));
  _mm256_store_ps(s->orr, _mm256_add_ps(Br, _mm256_mul_ps(_mm256_sub_ps(Lsr, Br), ttr)));
}
#endif

}  // namespace

namespace {

// Leaving the pool box from inside: t and face (box face numbering) of ray o + t d.
// `skip_top` ignores the surface (for rays reflected down from it).
float PoolExit(const V3& o, const V3& d, const V3& hi, float depth, bool skip_top, int* face) {
  constexpr float kEps = 1e-12f;
  const float tx = d.x > kEps ? (hi.x - o.x) / d.x : (d.x < -kEps ? (-hi.x - o.x) / d.x : kNoHit);
  const float ty = d.y > kEps ? (hi.y - o.y) / d.y : (d.y < -kEps ? (-hi.y - o.y) / d.y : kNoHit);
  float tz = d.z > kEps ? (depth - o.z) / d.z : (d.z < -kEps && !skip_top ? -o.z / d.z : kNoHit);
  if (!(tz > 0.f)) tz = kNoHit;
  float t = tx;
  int f = d.x > 0.f ? 1 : 0;
  if (ty < t) {
    t = ty;
    f = d.y > 0.f ? 3 : 2;
  }
  if (tz < t) {
    t = tz;
    f = d.z > 0.f ? 5 : 4;
  }
  *face = f;
  return std::max(t, 0.f);
}

}  // namespace

V3 SceneRenderer::Impl::TracePool(const CameraFrame& f, const V3& d_C) const {
  const V3 d = f.R_WC * d_C;
  const V3 hi(static_cast<float>(0.5 * world.pool.length_m), static_cast<float>(0.5 * world.pool.width_m), 0.f);
  const float depth = static_cast<float>(world.pool.depth_m);
  int face;
  const float t = PoolExit(f.o_W, d, hi, depth, false, &face);
  const V3 p = f.o_W + d * t;
  auto cos_face = [&](const V3& dir, int fc) {
    return std::abs(fc <= 1 ? dir.x : (fc <= 3 ? dir.y : dir.z));
  };
  V3 L;
  if (face != 4) {
    L = ShadePoolFace(f, face, p, t, cos_face(d, face));
  } else {
    // The surface from below: Snell's window (sky) inside the critical angle, total
    // internal reflection of the pool outside it; ripples tilt the normal.
    const float* rp = tex.ripple.Fetch(p.x, p.y);
    const V3 n = Normalized(V3(rp[0], rp[1], 1.f));  // towards the water (down is +z_W)
    const float ci = -Dot(d, n);  // cos of incidence
    const float s2t = kWaterIor * kWaterIor * std::max(0.f, 1.f - ci * ci);
    float R = 1.f;
    if (s2t < 1.f) {
      const float ct = std::sqrt(1.f - s2t);
      const float r0 = 0.02f;
      const float m = 1.f - ct;
      R = r0 + (1.f - r0) * m * m * m * m * m;
    }
    V3 rd = d + n * (2.f * ci);
    rd.z = std::max(rd.z, 0.02f);
    rd = Normalized(rd);
    int face2;
    const float t2 = PoolExit(p, rd, hi, depth, true, &face2);
    const V3 p2 = p + rd * t2;
    const V3 L2 = ShadePoolFace(f, face2, p2, t + t2, cos_face(rd, face2));
    const V3 refl = Water(f, L2, t2, d_C);  // along the reflected leg
    const V3 sky = V3(1.0f, 0.98f, 0.94f) * (f.sky_radiance * 255.f);
    L = (refl * R + sky * (1.f - R)) * rp[2];
  }
  return Water(f, L, t, d_C);
}

void SceneRenderer::Impl::TracePoolRays(const CameraFrame& f, const float* dxc, const float* dyc,
                                        const float* dzc, const float* vig, const int* idx, int n,
                                        float* bgr) const {
  auto put = [&](int j, const V3& cs) {  // PoolRow's vignetting and clamp, 3 floats
#if defined(__SSE2__)
    alignas(16) float c4[4];
    _mm_store_ps(c4, _mm_min_ps(_mm_mul_ps(_mm_setr_ps(cs.x, cs.y, cs.z, 0.f), _mm_set1_ps(vig[j])),
                                _mm_set1_ps(255.f)));
    std::copy(c4, c4 + 3, bgr + 3 * j);
#else
    const V3 c = cs * vig[j];
    bgr[3 * j] = std::min(c.x, 255.f), bgr[3 * j + 1] = std::min(c.y, 255.f), bgr[3 * j + 2] = std::min(c.z, 255.f);
#endif
  };
  int i0 = 0;
#if defined(__x86_64__) && defined(__GNUC__)
  const SurfaceConsts k{&f,
                        V3(static_cast<float>(0.5 * world.pool.length_m), static_cast<float>(0.5 * world.pool.width_m), 0.f),
                        static_cast<float>(world.pool.depth_m), beam_inv_se};
  for (; n - i0 >= 2; i0 += 8) {  // batches of 8, the last of at least 2
    const int lanes = std::min(8, n - i0);
    SurfaceLanes s;
    for (int i = 0; i < 8; ++i) {
      const int j = idx[i0 + std::min(i, lanes - 1)];  // unused lanes: a copy of the last
      s.cx[i] = dxc[j], s.cy[i] = dyc[j], s.cz[i] = dzc[j];
    }
    SurfaceExitAvx2(k, &s);
    for (int i = 0; i < 8; ++i) {
      const float* rp = tex.ripple.Fetch(s.px[i], s.py[i]);
      s.r0[i] = rp[0], s.r1[i] = rp[1], s.r2[i] = rp[2];
    }
    SurfaceReflectAvx2(k, &s);
    for (int i = 0; i < 8; ++i) {
      // ShadePoolFace's texture read (not for lanes that TracePool redoes: their leg is
      // not a surface reflection and may be anything).
      if (s.face[i] != 4) {
        s.ab[i] = s.ag[i] = s.ar[i] = s.pool_e[i] = 0.f;
        continue;
      }
      const int face2 = s.face2[i];
      float u, v;
      internal::PoolFaceUv(world.pool, face2, V3(s.qx[i], s.qy[i], s.qz[i]), &u, &v);
      const float fp = s.path[i] * sample_angle_rad / std::max(s.cosn[i], 0.05f);
      const int level = std::clamp(internal::FloorLog2(fp / tex.texel0_m), 0, tex.levels - 1);
      const V3 albedo = tex.face[face2].Bilinear(u, v, level);
      s.ab[i] = albedo.x, s.ag[i] = albedo.y, s.ar[i] = albedo.z;
      s.pool_e[i] = f.pool_irradiance[face2];
    }
    SurfaceShadeAvx2(k, &s);
    for (int i = 0; i < lanes; ++i) {
      const int j = idx[i0 + i];
      // TracePool's own exit decides; a ray it sees leave elsewhere goes through it.
      put(j, s.face[i] == 4 ? V3(s.ob[i], s.og[i], s.orr[i]) : TracePool(f, V3(dxc[j], dyc[j], dzc[j])));
    }
  }
#endif
  for (int i = i0; i < n; ++i) put(idx[i], TracePool(f, V3(dxc[idx[i]], dyc[idx[i]], dzc[idx[i]])));
}

}  // namespace stereodock::render
