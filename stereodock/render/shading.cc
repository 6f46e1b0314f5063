// Shading of a surface point seen from a camera (docs/rendering.md "Light and water model"):
// sky and pool light dimmed by the depth, the two LEDs with their beam, Blinn-Phong
// highlights, then the water to the camera. The scalar code (ShadeLit, ShadeC, ShadeSmall)
// and its 8-lane AVX2 kernel (ShadeAvx2, the same operations in the same order).
#include <algorithm>
#include <cmath>

#include "stereodock/render/scene_impl.h"
#include "stereodock/render/scene_lanes.h"

namespace stereodock::render {

using internal::Dot;
using internal::Led;
using internal::Normalized;
using internal::ShadeConsts;
using internal::SmallLanes;
using internal::SmallObject;

V3 SceneRenderer::Impl::ShadeC(const CameraFrame& f, const V3& d, float t, const V3& n,
                               const V3& albedo, float spec, float ao, bool hole_shadow) const {
  return ShadeLit<false>(f, d, t, n, albedo, spec, ao, hole_shadow, nullptr);
}

template <bool kShadows>
V3 SceneRenderer::Impl::ShadeLit(const CameraFrame& f, const V3& d, float t, const V3& n, const V3& albedo,
                                 float spec, float ao, bool hole_shadow, const LightVis* vis) const {
  const V3 p = d * t;
  const float depth = std::max(0.f, f.o_W.z + Dot(f.depth_row, p));
  const V3& Tz = f.Trans(depth);
  const float g = static_cast<float>(options.light.ground_fraction);
  const float hemi = g + (1.f - g) * (0.5f + 0.5f * Dot(n, f.up_C));
  const float ns = std::max(0.f, Dot(n, f.sky_C));
  float e_sky_dir = f.sky * ns * (hole_shadow ? ao : 1.f);
  if constexpr (kShadows) e_sky_dir *= vis->sky;
  const float e_sky = f.ambient * hemi * ao + e_sky_dir;
  V3 E = Tz * e_sky;
  V3 S(0, 0, 0);
  if (spec > 0.f && ns > 0.f) {
    const V3 hv = Normalized(f.sky_C - d);
    const float nh = Dot(n, hv);
    if (nh > 0.f) {
      float sky_spec = spec * f.sky * Phong(nh);
      if constexpr (kShadows) sky_spec *= vis->sky;
      S += Tz * sky_spec;
    }
  }
  for (int k = 0; k < f.n_leds; ++k) {
    const Led& led = f.led[k];
    const V3 v = led.pos_C - p;
    const float d2 = Dot(v, v);
    const float dist = std::sqrt(d2);
    const V3 l = v * (1.0f / dist);
    const float ndl = Dot(n, l);
    if (ndl <= 0.f) continue;
    const float beam = Beam(-l, led.axis_C);
    if (beam <= 0.f) continue;
    if (hole_shadow) {
      // Inside the hole the LED is seen only through the entrance: does the segment to the
      // LED cross the face plane within the hole's radius? (in M)
      const V3 p_M = f.o_M + f.R_MC * p, led_M = f.o_M + f.R_MC * led.pos_C;
      const float a = (face_x - p_M.x) / (led_M.x - p_M.x);
      const float y = p_M.y + a * (led_M.y - p_M.y) - hole_y, z = p_M.z + a * (led_M.z - p_M.z) - hole_z;
      if (!(a > 0.f && a < 1.f) || y * y + z * z > hole_r * hole_r) continue;
    }
    float e_led = f.led_power * beam / d2;
    if constexpr (kShadows) e_led *= vis->led[k];
    const V3 Tl = f.Trans(dist) * e_led;
    E += f.led_bgr * Tl * ndl;
    if (spec > 0.f) {
      const V3 hv = Normalized(l - d);
      const float nh = Dot(n, hv);
      if (nh > 0.f) S += f.led_bgr * Tl * (spec * Phong(nh));
    }
  }
  const V3 L = (albedo * E + S) * 255.f;
  return Water(f, L, t, d);
}

V3 SceneRenderer::Impl::ShadeBoxShadowed(const CameraFrame& f, const V3& d_C, const BoxHit& b) const {
  if (b.in_hole) return ShadeC(f, d_C, b.t, b.n_C, b.albedo, 0.f, b.ao, b.in_hole);  // no shadows inside
  const LightVis vis = BoxLightVis(f, d_C * b.t, b.n_C);
  return ShadeLit<true>(f, d_C, b.t, b.n_C, b.albedo, 0.f, b.ao, b.in_hole, &vis);
}

V3 SceneRenderer::Impl::ShadeSmall(const CameraFrame& f, const V3& d, float t, int k, float s) const {
  const SmallObject& ob = f.small[k];
  const V3 p = d * t;
  V3 n = ob.kind == SmallObject::Kind::kSphere ? (p - ob.c) * (1.0f / ob.r)
                                               : internal::CylinderNormal(p, ob.cyl, s);
  if (Dot(n, d) > 0.f) n = -n;  // inside of an open cylinder end
  return ShadeC(f, d, t, n, ob.albedo, ob.spec, 1.f, false);
}

namespace internal {

#if defined(__x86_64__) && defined(__GNUC__)
// albedo and specular weight per lane. The operations and their order are ShadeC's and
// Water's (no FMA): the same values.
STEREODOCK_AVX2 void ShadeAvx2(const ShadeConsts& k, SmallLanes* sl) {
  const CameraFrame& f = *k.f;
  const __m256 zero = _mm256_setzero_ps(), one = Splat8(1.f);
  const __m256i tlast = _mm256_set1_epi32(f.transmittance_last);
  const float* Tf = &f.transmittance[0].x;
  const __m256 shin = Splat8(k.shininess);
  const __m256 dx = _mm256_load_ps(sl->dx), dy = _mm256_load_ps(sl->dy), dz = _mm256_load_ps(sl->dz);
  const __m256 t = _mm256_load_ps(sl->t);
  const __m256 nx = _mm256_load_ps(sl->nx), ny = _mm256_load_ps(sl->ny), nz = _mm256_load_ps(sl->nz);
  const __m256 spec = _mm256_load_ps(sl->spec);
  const __m256 px = _mm256_mul_ps(dx, t), py = _mm256_mul_ps(dy, t), pz = _mm256_mul_ps(dz, t);
  const __m256 depth = Max0(_mm256_add_ps(
      Splat8(f.o_W.z), Dot8(Splat8(f.depth_row.x), Splat8(f.depth_row.y), Splat8(f.depth_row.z), px, py, pz)));
  __m256 tzb, tzg, tzr;
  Trans8(Tf, depth, tlast, &tzb, &tzg, &tzr);
  const float g = k.ground_fraction;
  const __m256 n_up = Dot8(nx, ny, nz, Splat8(f.up_C.x), Splat8(f.up_C.y), Splat8(f.up_C.z));
  const __m256 hemi = _mm256_add_ps(
      Splat8(g), _mm256_mul_ps(Splat8(1.f - g), _mm256_add_ps(Splat8(0.5f), _mm256_mul_ps(Splat8(0.5f), n_up))));
  const __m256 ns = Max0(Dot8(nx, ny, nz, Splat8(f.sky_C.x), Splat8(f.sky_C.y), Splat8(f.sky_C.z)));
  const __m256 e_sky = _mm256_add_ps(_mm256_mul_ps(Splat8(f.ambient), hemi), _mm256_mul_ps(Splat8(f.sky), ns));
  __m256 eb = _mm256_mul_ps(tzb, e_sky), eg = _mm256_mul_ps(tzg, e_sky), er = _mm256_mul_ps(tzr, e_sky);
  __m256 sb = zero, sg = zero, sr = zero;
  const __m256 has_spec = _mm256_cmp_ps(spec, zero, _CMP_GT_OQ);
  {
    const __m256 hx0 = _mm256_sub_ps(Splat8(f.sky_C.x), dx), hy0 = _mm256_sub_ps(Splat8(f.sky_C.y), dy),
                 hz0 = _mm256_sub_ps(Splat8(f.sky_C.z), dz);
    const __m256 inv = _mm256_div_ps(one, _mm256_sqrt_ps(Dot8(hx0, hy0, hz0, hx0, hy0, hz0)));
    const __m256 nh = Dot8(nx, ny, nz, _mm256_mul_ps(hx0, inv), _mm256_mul_ps(hy0, inv), _mm256_mul_ps(hz0, inv));
    const __m256 m = _mm256_and_ps(_mm256_and_ps(has_spec, _mm256_cmp_ps(ns, zero, _CMP_GT_OQ)),
                                   _mm256_cmp_ps(nh, zero, _CMP_GT_OQ));
    const __m256 a = _mm256_mul_ps(_mm256_mul_ps(spec, Splat8(f.sky)), Phong8(nh, shin));
    sb = _mm256_and_ps(m, _mm256_mul_ps(tzb, a));
    sg = _mm256_and_ps(m, _mm256_mul_ps(tzg, a));
    sr = _mm256_and_ps(m, _mm256_mul_ps(tzr, a));
  }
  const __m256 lcb = Splat8(f.led_bgr.x), lcg = Splat8(f.led_bgr.y), lcr = Splat8(f.led_bgr.z);
  for (int i = 0; i < f.n_leds; ++i) {
    const Led& led = f.led[i];
    const __m256 vx = _mm256_sub_ps(Splat8(led.pos_C.x), px), vy = _mm256_sub_ps(Splat8(led.pos_C.y), py),
                 vz = _mm256_sub_ps(Splat8(led.pos_C.z), pz);
    const __m256 d2 = Dot8(vx, vy, vz, vx, vy, vz);
    const __m256 dist = _mm256_sqrt_ps(d2);
    const __m256 inv = _mm256_div_ps(one, dist);
    const __m256 lx = _mm256_mul_ps(vx, inv), ly = _mm256_mul_ps(vy, inv), lz = _mm256_mul_ps(vz, inv);
    const __m256 ndl = Dot8(nx, ny, nz, lx, ly, lz);
    const __m256 sign = Splat8(-0.f);
    const __m256 bm = Beam8(_mm256_xor_ps(lx, sign), _mm256_xor_ps(ly, sign), _mm256_xor_ps(lz, sign), led.axis_C,
                            k.beam_inv_se);
    const __m256 ok = _mm256_and_ps(_mm256_cmp_ps(ndl, zero, _CMP_NLE_UQ), _mm256_cmp_ps(bm, zero, _CMP_NLE_UQ));
    __m256 tb, tg, tr;
    Trans8(Tf, dist, tlast, &tb, &tg, &tr);
    const __m256 w = _mm256_div_ps(_mm256_mul_ps(Splat8(f.led_power), bm), d2);
    tb = _mm256_mul_ps(tb, w);
    tg = _mm256_mul_ps(tg, w);
    tr = _mm256_mul_ps(tr, w);
    const __m256 cb = _mm256_mul_ps(lcb, tb), cg = _mm256_mul_ps(lcg, tg), cr = _mm256_mul_ps(lcr, tr);
    eb = _mm256_add_ps(eb, _mm256_and_ps(ok, _mm256_mul_ps(cb, ndl)));
    eg = _mm256_add_ps(eg, _mm256_and_ps(ok, _mm256_mul_ps(cg, ndl)));
    er = _mm256_add_ps(er, _mm256_and_ps(ok, _mm256_mul_ps(cr, ndl)));
    const __m256 hx0 = _mm256_sub_ps(lx, dx), hy0 = _mm256_sub_ps(ly, dy), hz0 = _mm256_sub_ps(lz, dz);
    const __m256 hinv = _mm256_div_ps(one, _mm256_sqrt_ps(Dot8(hx0, hy0, hz0, hx0, hy0, hz0)));
    const __m256 nh = Dot8(nx, ny, nz, _mm256_mul_ps(hx0, hinv), _mm256_mul_ps(hy0, hinv), _mm256_mul_ps(hz0, hinv));
    const __m256 m = _mm256_and_ps(_mm256_and_ps(ok, has_spec), _mm256_cmp_ps(nh, zero, _CMP_GT_OQ));
    const __m256 a = _mm256_mul_ps(spec, Phong8(nh, shin));
    sb = _mm256_add_ps(sb, _mm256_and_ps(m, _mm256_mul_ps(cb, a)));
    sg = _mm256_add_ps(sg, _mm256_and_ps(m, _mm256_mul_ps(cg, a)));
    sr = _mm256_add_ps(sr, _mm256_and_ps(m, _mm256_mul_ps(cr, a)));
  }
  const __m256 v255 = Splat8(255.f);
  const __m256 Lb = _mm256_mul_ps(_mm256_add_ps(_mm256_mul_ps(_mm256_load_ps(sl->ab), eb), sb), v255);
  const __m256 Lg = _mm256_mul_ps(_mm256_add_ps(_mm256_mul_ps(_mm256_load_ps(sl->ag), eg), sg), v255);
  const __m256 Lr = _mm256_mul_ps(_mm256_add_ps(_mm256_mul_ps(_mm256_load_ps(sl->ar), er), sr), v255);
  // Water.
  __m256 Bb, Bg, Br;
  WaterVeil8(f, dx, dy, dz, k.beam_inv_se, &Bb, &Bg, &Br);
  __m256 ttb, ttg, ttr;
  Trans8(Tf, t, tlast, &ttb, &ttg, &ttr);
  _mm256_store_ps(sl->cb, _mm256_add_ps(Bb, _mm256_mul_ps(_mm256_sub_ps(Lb, Bb), ttb)));
  _mm256_store_ps(sl->cg, _mm256_add_ps(Bg, _mm256_mul_ps(_mm256_sub_ps(Lg, Bg), ttg)));
  _mm256_store_ps(sl->cr, _mm256_add_ps(Br, _mm256_mul_ps(_mm256_sub_ps(Lr, Br), ttr)));
}
#endif

}  // namespace internal

}  // namespace stereodock::render
