// Scene renderer: per-camera ray tables, a reduced-resolution background pass (pool, block,
// plate) interpolated to full size, full-resolution ray casting of small objects and of
// background edges, supersampled object edges, bubbles, then seeded noise (docs/rendering.md).
#include "stereodock/render/scene_renderer.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#endif

#include "stereodock/common/check.h"
#include "stereodock/common/cpu_features.h"
#include "stereodock/render/scene_impl.h"
#include "stereodock/render/scene_lanes.h"

namespace stereodock::render {

using geometry::Isometry3;
using geometry::Side;
using geometry::Vec3;
using internal::BoxConsts;
using internal::BoxLanes;
using internal::BuildTransmittance;
using internal::Cylinder;
using internal::Dot;
using internal::HasAvx2;
using internal::Normalized;
using internal::ShadeConsts;
using internal::SmallLanes;
using internal::SmallObject;
using internal::SphereRect;
using internal::kBlock;
using internal::kIdBlock;
using internal::kIdPlate;
using internal::kIdPool;
using internal::kNear;
using internal::kNoHit;
using internal::kTile;
using internal::kWaterIor;

namespace {

enum : std::uint8_t {
  kNeedSmall = 1,   // in a small object's rectangle
  kNeedFull = 2,    // in a disagreeing cell: trace the background too
  kNeedEdge = 4,    // on an edge between background objects
  kHasSmall = 8,    // a small object contributes to the pixel
};

std::uint8_t Sat8(float v) {
  const int i = static_cast<int>(v + 0.5f);
  return static_cast<std::uint8_t>(std::clamp(i, 0, 255));
}

// Can a ray of a culling block (unit axis a, spread sp = max |d - a| over its rays) reach
// the small object, i.e. pass within its coverage reach? Conservative: for any point p,
// dist(p, line d) >= dist(p, line a) - |p| |d - a|; for a cylinder the point of its axis
// segment nearest to the line of a (distance to a line is convex along the segment).
bool BlockMayReach(const SmallObject& ob, const V3& a, float sp) {
  V3 p = ob.c;
  if (ob.kind == SmallObject::Kind::kCylinder) {
    const Cylinder& k = ob.cyl;
    const float du = Dot(a, k.u), n2 = 1.f - du * du;
    if (!(n2 > 1e-6f)) return true;
    const float sc = std::clamp((Dot(a, k.b) * du - k.bu) / n2, 0.f, k.len);
    p = k.b + k.u * sc;
  }
  const V3 q = p - a * Dot(p, a);
  const float R = ob.cull_r + ob.cull_far * sp;
  return Dot(q, q) < R * R;
}


// One output row of the vertical interpolation: (h0·w0 + h1·w1 + 64·noise + 32) / 64,
// saturated to 8 bit (h in DN × 4, weights in 1/16). Returns how many bytes it wrote (a
// multiple of the vector width); the caller finishes the row.
#if defined(__x86_64__) && defined(__GNUC__)
__attribute__((target("avx2"))) int VerticalRowAvx2(const std::int16_t* h0, const std::int16_t* h1,
                                                    std::int16_t w0, std::int16_t w1,
                                                    const std::int8_t* nz, std::uint8_t* dst, int n) {
  const __m256i vw0 = _mm256_set1_epi16(w0), vw1 = _mm256_set1_epi16(w1), round = _mm256_set1_epi16(32);
  int b = 0;
  for (; b + 32 <= n; b += 32) {
    const __m256i a0 = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(h0 + b));
    const __m256i a1 = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(h0 + b + 16));
    const __m256i c0 = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(h1 + b));
    const __m256i c1 = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(h1 + b + 16));
    const __m256i n0 = _mm256_slli_epi16(
        _mm256_cvtepi8_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(nz + b))), 6);
    const __m256i n1 = _mm256_slli_epi16(
        _mm256_cvtepi8_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(nz + b + 16))), 6);
    __m256i v0 = _mm256_add_epi16(_mm256_mullo_epi16(a0, vw0), _mm256_mullo_epi16(c0, vw1));
    __m256i v1 = _mm256_add_epi16(_mm256_mullo_epi16(a1, vw0), _mm256_mullo_epi16(c1, vw1));
    v0 = _mm256_srai_epi16(_mm256_add_epi16(_mm256_add_epi16(v0, n0), round), 6);
    v1 = _mm256_srai_epi16(_mm256_add_epi16(_mm256_add_epi16(v1, n1), round), 6);
    // packus works within 128-bit lanes: restore the order.
    const __m256i packed = _mm256_permute4x64_epi64(_mm256_packus_epi16(v0, v1), 0xd8);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(dst + b), packed);
  }
  return b;
}
#endif

#if defined(__x86_64__) && defined(__GNUC__)
// VerticalRowAvx2 64 bytes at a time (AVX512BW, chosen at run time): the same integer steps.
#pragma GCC diagnostic push  // GCC 12's AVX-512 headers trip -Wuninitialized (bug 105593)
#pragma GCC diagnostic ignored "-Wuninitialized"
#if !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
__attribute__((target("avx512f,avx512bw"))) int VerticalRowAvx512(const std::int16_t* h0, const std::int16_t* h1,
                                                                std::int16_t w0, std::int16_t w1,
                                                                const std::int8_t* nz, std::uint8_t* dst, int n) {
  const __m512i vw0 = _mm512_set1_epi16(w0), vw1 = _mm512_set1_epi16(w1), round = _mm512_set1_epi16(32);
  const __m512i order = _mm512_setr_epi64(0, 2, 4, 6, 1, 3, 5, 7);
  int b = 0;
  for (; b + 64 <= n; b += 64) {
    const __m512i a0 = _mm512_loadu_si512(h0 + b), a1 = _mm512_loadu_si512(h0 + b + 32);
    const __m512i c0 = _mm512_loadu_si512(h1 + b), c1 = _mm512_loadu_si512(h1 + b + 32);
    const __m512i n0 = _mm512_slli_epi16(
        _mm512_cvtepi8_epi16(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(nz + b))), 6);
    const __m512i n1 = _mm512_slli_epi16(
        _mm512_cvtepi8_epi16(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(nz + b + 32))), 6);
    __m512i v0 = _mm512_add_epi16(_mm512_mullo_epi16(a0, vw0), _mm512_mullo_epi16(c0, vw1));
    __m512i v1 = _mm512_add_epi16(_mm512_mullo_epi16(a1, vw0), _mm512_mullo_epi16(c1, vw1));
    v0 = _mm512_srai_epi16(_mm512_add_epi16(_mm512_add_epi16(v0, n0), round), 6);
    v1 = _mm512_srai_epi16(_mm512_add_epi16(_mm512_add_epi16(v1, n1), round), 6);
    // packus works within 128-bit lanes: restore the order.
    _mm512_storeu_si512(dst + b, _mm512_permutexvar_epi64(order, _mm512_packus_epi16(v0, v1)));
  }
  return b;
}
#pragma GCC diagnostic pop
#endif

int VerticalRowSse2(const std::int16_t* h0, const std::int16_t* h1, std::int16_t w0, std::int16_t w1,
                    const std::int8_t* nz, std::uint8_t* dst, int n) {
  int b = 0;
#if defined(__SSE2__)
  const __m128i vw0 = _mm_set1_epi16(w0), vw1 = _mm_set1_epi16(w1), round = _mm_set1_epi16(32);
  for (; b + 16 <= n; b += 16) {
    const __m128i a0 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(h0 + b));
    const __m128i a1 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(h0 + b + 8));
    const __m128i c0 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(h1 + b));
    const __m128i c1 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(h1 + b + 8));
    const __m128i nn = _mm_loadu_si128(reinterpret_cast<const __m128i*>(nz + b));
    // int8 -> int16 (sign-extended), times 64.
    const __m128i n0 = _mm_slli_epi16(_mm_srai_epi16(_mm_unpacklo_epi8(nn, nn), 8), 6);
    const __m128i n1 = _mm_slli_epi16(_mm_srai_epi16(_mm_unpackhi_epi8(nn, nn), 8), 6);
    __m128i v0 = _mm_add_epi16(_mm_mullo_epi16(a0, vw0), _mm_mullo_epi16(c0, vw1));
    __m128i v1 = _mm_add_epi16(_mm_mullo_epi16(a1, vw0), _mm_mullo_epi16(c1, vw1));
    v0 = _mm_srai_epi16(_mm_add_epi16(_mm_add_epi16(v0, n0), round), 6);
    v1 = _mm_srai_epi16(_mm_add_epi16(_mm_add_epi16(v1, n1), round), 6);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(dst + b), _mm_packus_epi16(v0, v1));
  }
#else
  (void)h0, (void)h1, (void)w0, (void)w1, (void)nz, (void)dst, (void)n;
#endif
  return b;
}

bool HasAvx512() { return stereodock::internal::CpuHasAvx512(); }

int VerticalRow(bool avx2, const std::int16_t* h0, const std::int16_t* h1, std::int16_t w0, std::int16_t w1,
                const std::int8_t* nz, std::uint8_t* dst, int n) {
#if defined(__x86_64__) && defined(__GNUC__)
  if (avx2) {
    const int b = HasAvx512() ? VerticalRowAvx512(h0, h1, w0, w1, nz, dst, n) : 0;
    return b + VerticalRowAvx2(h0 + b, h1 + b, w0, w1, nz + b, dst + b, n - b);
  }
#endif
  return VerticalRowSse2(h0, h1, w0, w1, nz, dst, n);
}

#if defined(__x86_64__) && defined(__GNUC__)
// `cast`'s small_query and choice of the front object, for the lanes' masks at once: per
// lane the front sample (first minimum of depth over the found samples, in object order),
// how many samples were found and how many of them hit.
using internal::Clamp8;
using internal::Dot8;
using internal::Max0;
using internal::Sel8;
using internal::Splat8;

STEREODOCK_AVX2 void SmallQueryAvx2(const SmallObject* small, float fxp, SmallLanes* sl) {
  const __m256 zero = _mm256_setzero_ps(), one = Splat8(1.f), half = Splat8(0.5f);
  const __m256 dx = _mm256_load_ps(sl->dx), dy = _mm256_load_ps(sl->dy), dz = _mm256_load_ps(sl->dz);
  __m256 fdepth = zero, ft = zero, fs = zero, fcov = zero, fhit = zero, have = zero;
  __m256i fk = _mm256_set1_epi32(-1), nfound = _mm256_setzero_si256(), nhit = _mm256_setzero_si256();
  std::uint64_t any = 0;
  for (int i = 0; i < 8; ++i) any |= sl->mask[i];
  const __m256 vfxp = Splat8(fxp);
  for (std::uint64_t mm = any; mm; mm &= mm - 1) {
    const int k = __builtin_ctzll(mm);
    const std::uint64_t bit = std::uint64_t{1} << k;
    auto on = [&](int i) { return (sl->mask[i] & bit) ? -1 : 0; };
    __m256 valid = _mm256_castsi256_ps(_mm256_setr_epi32(on(0), on(1), on(2), on(3), on(4), on(5), on(6), on(7)));
    const SmallObject& ob = small[k];
    __m256 cov, t, s, hit;
    if (ob.kind == SmallObject::Kind::kSphere) {
      const __m256 r = Splat8(ob.r);
      const __m256 b = Dot8(dx, dy, dz, Splat8(ob.c.x), Splat8(ob.c.y), Splat8(ob.c.z));
      valid = _mm256_and_ps(valid, _mm256_cmp_ps(b, zero, _CMP_NLE_UQ));
      const __m256 perp2 = Max0(_mm256_sub_ps(Splat8(ob.c2), _mm256_mul_ps(b, b)));
      valid = _mm256_and_ps(valid, _mm256_cmp_ps(perp2, Splat8(ob.reach2), _CMP_NGE_UQ));
      const __m256 perp = _mm256_sqrt_ps(perp2);
      cov = Clamp8(_mm256_sub_ps(half, _mm256_mul_ps(_mm256_sub_ps(perp, r), Splat8(ob.kappa))), zero, one);
      const __m256 t2 = _mm256_sub_ps(b, _mm256_sqrt_ps(_mm256_sub_ps(Splat8(ob.r * ob.r), perp2)));
      hit = _mm256_and_ps(_mm256_cmp_ps(perp, r, _CMP_LT_OQ), _mm256_cmp_ps(t2, zero, _CMP_GT_OQ));
      t = Sel8(hit, t2, b);
      s = zero;
    } else {
      const Cylinder& c = ob.cyl;
      const __m256 r = Splat8(c.r), len = Splat8(c.len), bu = Splat8(c.bu);
      const __m256 ux = Splat8(c.u.x), uy = Splat8(c.u.y), uz = Splat8(c.u.z);
      const __m256 bx = Splat8(c.b.x), by = Splat8(c.b.y), bz = Splat8(c.b.z);
      const __m256 du = Dot8(dx, dy, dz, ux, uy, uz);
      const __m256 n2 = _mm256_sub_ps(one, _mm256_mul_ps(du, du));
      valid = _mm256_and_ps(valid, _mm256_cmp_ps(n2, Splat8(1e-8f), _CMP_NLT_UQ));
      const __m256 db = Dot8(dx, dy, dz, bx, by, bz);
      const __m256 inv_n2 = _mm256_div_ps(one, n2);
      const __m256 tc = _mm256_mul_ps(_mm256_sub_ps(db, _mm256_mul_ps(du, bu)), inv_n2);
      valid = _mm256_and_ps(valid, _mm256_cmp_ps(tc, zero, _CMP_NLE_UQ));
      const __m256 sc2 = _mm256_mul_ps(_mm256_sub_ps(_mm256_mul_ps(db, du), bu), inv_n2);
      const __m256 qx = _mm256_sub_ps(_mm256_mul_ps(dx, tc), _mm256_add_ps(bx, _mm256_mul_ps(ux, sc2)));
      const __m256 qy = _mm256_sub_ps(_mm256_mul_ps(dy, tc), _mm256_add_ps(by, _mm256_mul_ps(uy, sc2)));
      const __m256 qz = _mm256_sub_ps(_mm256_mul_ps(dz, tc), _mm256_add_ps(bz, _mm256_mul_ps(uz, sc2)));
      const __m256 perp2 = Dot8(qx, qy, qz, qx, qy, qz);
      const __m256 reach = _mm256_add_ps(r, _mm256_div_ps(tc, vfxp));
      valid = _mm256_and_ps(valid, _mm256_cmp_ps(perp2, _mm256_mul_ps(reach, reach), _CMP_NGE_UQ));
      const __m256 perp = _mm256_sqrt_ps(perp2);
      const __m256 inaxis = _mm256_and_ps(_mm256_cmp_ps(sc2, zero, _CMP_GE_OQ), _mm256_cmp_ps(sc2, len, _CMP_LE_OQ));
      cov = _mm256_and_ps(inaxis, Clamp8(_mm256_sub_ps(half, _mm256_mul_ps(_mm256_sub_ps(perp, r), _mm256_div_ps(vfxp, tc))), zero, one));
      s = Clamp8(sc2, zero, len);
      const __m256 t2 = _mm256_sub_ps(tc, _mm256_sqrt_ps(_mm256_mul_ps(_mm256_sub_ps(Splat8(c.r * c.r), perp2), inv_n2)));
      const __m256 sh = _mm256_sub_ps(_mm256_mul_ps(t2, du), bu);
      hit = _mm256_and_ps(_mm256_and_ps(_mm256_cmp_ps(perp, r, _CMP_LT_OQ), _mm256_cmp_ps(t2, zero, _CMP_GT_OQ)),
                          _mm256_and_ps(_mm256_cmp_ps(sh, zero, _CMP_GE_OQ), _mm256_cmp_ps(sh, len, _CMP_LE_OQ)));
      t = Sel8(hit, t2, tc);
      s = Sel8(hit, sh, s);
      // std::max(cov, 0.5f): (cov < 0.5) ? 0.5 : cov.
      cov = Sel8(hit, Sel8(_mm256_cmp_ps(cov, half, _CMP_LT_OQ), half, cov), cov);
    }
    const __m256 found = _mm256_and_ps(valid, _mm256_or_ps(_mm256_cmp_ps(cov, zero, _CMP_GT_OQ), hit));
    const __m256 take = _mm256_and_ps(found, _mm256_or_ps(_mm256_cmp_ps(have, zero, _CMP_EQ_OQ),
                                                          _mm256_cmp_ps(t, fdepth, _CMP_LT_OQ)));
    // (`have` is 0 or all-ones bits, a NaN as a float: EQ_OQ is true only for 0.)
    fdepth = Sel8(take, t, fdepth);
    ft = Sel8(take, t, ft);
    fs = Sel8(take, s, fs);
    fcov = Sel8(take, cov, fcov);
    fhit = Sel8(take, hit, fhit);
    fk = _mm256_castps_si256(Sel8(take, _mm256_castsi256_ps(_mm256_set1_epi32(k)), _mm256_castsi256_ps(fk)));
    have = _mm256_or_ps(have, found);
    nfound = _mm256_sub_epi32(nfound, _mm256_castps_si256(found));
    nhit = _mm256_sub_epi32(nhit, _mm256_castps_si256(_mm256_and_ps(found, hit)));
  }
  _mm256_store_ps(sl->depth, fdepth);
  _mm256_store_ps(sl->t, ft);
  _mm256_store_ps(sl->s, fs);
  _mm256_store_ps(sl->cov, fcov);
  _mm256_store_si256(reinterpret_cast<__m256i*>(sl->front), fk);
  _mm256_store_si256(reinterpret_cast<__m256i*>(sl->hit), _mm256_castps_si256(fhit));
  _mm256_store_si256(reinterpret_cast<__m256i*>(sl->nfound), nfound);
  _mm256_store_si256(reinterpret_cast<__m256i*>(sl->nhit), nhit);
}
#endif

}  // namespace

RayEntry SceneRenderer::Impl::RayAt(int cam, float u, float v) const {
  const float uc = std::clamp(u, 0.f, static_cast<float>(width - 1));
  const float vc = std::clamp(v, 0.f, static_cast<float>(height - 1));
  const int x0 = std::min(static_cast<int>(uc), width - 2), y0 = std::min(static_cast<int>(vc), height - 2);
  const float a = uc - x0, b = vc - y0;
  const RayEntry* r = &rays[cam][static_cast<std::size_t>(y0) * width + x0];
  auto lerp = [](const RayEntry& p, const RayEntry& q, float t) {
    return RayEntry{p.d + (q.d - p.d) * t, p.vig + (q.vig - p.vig) * t};
  };
  const RayEntry top = lerp(r[0], r[1], a), bot = lerp(r[width], r[width + 1], a);
  RayEntry e = lerp(top, bot, b);
  e.d = Normalized(e.d);
  return e;
}

V3 SceneRenderer::Impl::BackgroundAt(const Scratch& sc, float u, float v) const {
  const float su = std::clamp((u + 0.5f) / background_scale - 0.5f, 0.f, static_cast<float>(reduced_w - 1));
  const float sv = std::clamp((v + 0.5f) / background_scale - 0.5f, 0.f, static_cast<float>(reduced_h - 1));
  const int j0 = std::min(static_cast<int>(su), std::max(0, reduced_w - 2));
  const int i0 = std::min(static_cast<int>(sv), std::max(0, reduced_h - 2));
  const int j1 = std::min(j0 + 1, reduced_w - 1), i1 = std::min(i0 + 1, reduced_h - 1);
  const float a = su - j0, b = sv - i0;
  auto at = [&](int i, int j) {
    const float* p = &sc.reduced_bgr[3 * (static_cast<std::size_t>(i) * reduced_w + j)];
    return V3(p[0], p[1], p[2]);
  };
  const V3 top = at(i0, j0) + (at(i0, j1) - at(i0, j0)) * a;
  const V3 bot = at(i1, j0) + (at(i1, j1) - at(i1, j0)) * a;
  return top + (bot - top) * b;
}

// ---------------------------------------------------------------------------------------
// Rendering one camera
// ---------------------------------------------------------------------------------------

void SceneRenderer::Impl::RenderCamera(int cam, const CameraFrame& f, const FrameEffects& fe,
                                       Scratch* sc, cv::Mat* out, RenderStats* st) const {
  const bool use_avx2 = HasAvx2() && !force_sse2;
#if defined(__x86_64__) && defined(__GNUC__)
  const ShadeConsts shade_k{&f, static_cast<float>(options.light.ground_fraction), beam_inv_se, shininess};
#endif
  const internal::NoiseTexture::Offsets noff = noise.For(fe.noise_seed, cam);
  const bool noisy = noise.enabled();
  sc->noise_rows.resize(height);
  for (int y = 0; y < height; ++y) sc->noise_rows[y] = noisy ? noise.Row(noff, y) : nullptr;
  auto noise_row = [&](int y) -> const std::int8_t* { return sc->noise_rows[y]; };

  // 1. Reduced background pass: pool, block, plate.
  sc->reduced_bgr.resize(3 * static_cast<std::size_t>(reduced_w) * reduced_h + 1);  // + 1: PoolRow's 4-wide stores
  sc->reduced_id.resize(static_cast<std::size_t>(reduced_w) * reduced_h);
  const RayEntry* lr = reduced_rays[cam].data();
  // Box samples outside the hole are shaded 8 at a time with AVX2 (ShadeAvx2: ShadeC's
  // operations, spec 0 and ao 1 as for every box face, so the same values).
  SmallLanes boxes;
  int nbox = 0;
  std::size_t box_k[8];
  float box_vig[8];
  auto flush_boxes = [&] {
#if defined(__x86_64__) && defined(__GNUC__)
    if (nbox == 0) return;
    for (int i = nbox; i < 8; ++i) boxes.CopyShadeInputs(i, 0);
    ShadeAvx2(shade_k, &boxes);
    for (int i = 0; i < nbox; ++i) {
      const V3 c = V3(boxes.cb[i], boxes.cg[i], boxes.cr[i]) * box_vig[i];
      float* p = &sc->reduced_bgr[3 * box_k[i]];
      p[0] = std::min(c.x, 255.f);
      p[1] = std::min(c.y, 255.f);
      p[2] = std::min(c.z, 255.f);
    }
    nbox = 0;
#endif
  };
  for (int i = 0; i < reduced_h; ++i) {
    const std::size_t k0 = static_cast<std::size_t>(i) * reduced_w;
    PoolRow(f, &reduced_ray_soa[cam][0][k0], &reduced_ray_soa[cam][1][k0], &reduced_ray_soa[cam][2][k0], &reduced_ray_soa[cam][3][k0], reduced_w, sc,
            &sc->reduced_bgr[3 * k0]);
    std::fill(&sc->reduced_id[k0], &sc->reduced_id[k0] + reduced_w, std::uint8_t{kIdPool});
    // Samples in tiles with boxes: the block and plate in front of the pool.
    const int ys = std::min(height - 1, background_scale * i + (background_scale - 1) / 2);
    const std::uint8_t* tb = &f.tile_big[static_cast<std::size_t>(ys / kTile) * tiles_x];
    for (int tx = 0; tx < tiles_x; ++tx) {
      const unsigned bits = tb[tx];
      if (!bits) continue;
      for (int j = tile_j0[tx]; j < tile_j0[tx + 1]; ++j) {
        const std::size_t k = k0 + j;
        const RayEntry& r = lr[k];
        BoxHit bh;
        TraceBoxes(f, r.d, bits, &bh);
        if (!(bh.t < kNoHit)) continue;
        sc->reduced_id[k] = bh.id;
        if (use_avx2 && !bh.in_hole && !shadows_on) {
          boxes.dx[nbox] = r.d.x, boxes.dy[nbox] = r.d.y, boxes.dz[nbox] = r.d.z, boxes.t[nbox] = bh.t;
          boxes.nx[nbox] = bh.n_C.x, boxes.ny[nbox] = bh.n_C.y, boxes.nz[nbox] = bh.n_C.z;
          boxes.ab[nbox] = bh.albedo.x, boxes.ag[nbox] = bh.albedo.y, boxes.ar[nbox] = bh.albedo.z;
          boxes.spec[nbox] = 0.f;
          box_k[nbox] = k;
          box_vig[nbox] = r.vig;
          if (++nbox == 8) flush_boxes();
          continue;
        }
        V3 c = ShadeBox(f, r.d, bh) * r.vig;
        float* p = &sc->reduced_bgr[3 * k];
        p[0] = std::min(c.x, 255.f);
        p[1] = std::min(c.y, 255.f);
        p[2] = std::min(c.z, 255.f);
      }
    }
  }
  flush_boxes();
  if (st) st->background_samples += static_cast<long>(reduced_w) * reduced_h;

  // 2. Cells whose samples disagree on the object: ray-cast at full resolution.
  const int ew = reduced_w + 1, eh = reduced_h + 1;
  sc->cell_differs.assign(static_cast<std::size_t>(ew) * eh, 0);
  auto lid = [&](int i, int j) {
    return sc->reduced_id[static_cast<std::size_t>(std::clamp(i, 0, reduced_h - 1)) * reduced_w + std::clamp(j, 0, reduced_w - 1)];
  };
  {
    // Extended id grid (replicated border): extended cell (ci, cj) spans ids (ci..ci+1, cj..cj+1).
    const int xw = reduced_w + 2;
    sc->reduced_id_ext.resize(static_cast<std::size_t>(xw) * (reduced_h + 2));
    for (int i = -1; i <= reduced_h; ++i) {
      std::uint8_t* row = &sc->reduced_id_ext[static_cast<std::size_t>(i + 1) * xw];
      const std::uint8_t* src = &sc->reduced_id[static_cast<std::size_t>(std::clamp(i, 0, reduced_h - 1)) * reduced_w];
      row[0] = src[0];
      std::copy(src, src + reduced_w, row + 1);
      row[reduced_w + 1] = src[reduced_w - 1];
    }
    for (int ci = 0; ci < eh; ++ci) {
      const std::uint8_t* r0 = &sc->reduced_id_ext[static_cast<std::size_t>(ci) * xw];
      const std::uint8_t* r1 = r0 + xw;
      std::uint8_t* cell = &sc->cell_differs[static_cast<std::size_t>(ci) * ew];
      for (int cj = 0; cj < ew; ++cj) {
        const std::uint8_t a = r0[cj];
        cell[cj] = static_cast<std::uint8_t>((r0[cj + 1] != a) | (r1[cj] != a) | (r1[cj + 1] != a));
      }
    }
  }
  // 3. Interpolate to full size: horizontally at the reduced rows (DN × 4, int16), then
  // vertically with the noise fused in (saturating to 8 bit).
  const int rowb = 3 * width;
  sc->wide_rows.resize(static_cast<std::size_t>(reduced_h) * rowb);
  for (int i = 0; i < reduced_h; ++i) {
    const float* src = &sc->reduced_bgr[3 * static_cast<std::size_t>(i) * reduced_w];
    std::int16_t* dst = &sc->wide_rows[static_cast<std::size_t>(i) * rowb];
    int x = 0;
#if defined(__SSE2__)
    if (background_scale == 4) {
      // Pixels 4j+2 .. 4j+9 lie between samples j, j+1, j+2 with weights 1/8, 3/8, 5/8,
      // 7/8: 24 values from 4 loads and shuffles per two intervals.
      for (; x < 2; ++x)
        for (int c = 0; c < 3; ++c) dst[3 * x + c] = static_cast<std::int16_t>(4.0f * src[c] + 0.5f);
      const __m128 k4 = _mm_set1_ps(4.0f / 8.0f);
      const __m128 wa0 = _mm_mul_ps(_mm_setr_ps(7, 7, 7, 5), k4), wb0 = _mm_mul_ps(_mm_setr_ps(1, 1, 1, 3), k4);
      const __m128 wa1 = _mm_mul_ps(_mm_setr_ps(5, 5, 3, 3), k4), wb1 = _mm_mul_ps(_mm_setr_ps(3, 3, 5, 5), k4);
      const __m128 wa2 = _mm_mul_ps(_mm_setr_ps(3, 1, 1, 1), k4), wb2 = _mm_mul_ps(_mm_setr_ps(5, 7, 7, 7), k4);
      auto interval = [&](const float* v, __m128i* o0, __m128i* o1, __m128i* o2) {
        const __m128 a = _mm_loadu_ps(v), b = _mm_loadu_ps(v + 3);
        const __m128 r0 = _mm_add_ps(_mm_mul_ps(_mm_shuffle_ps(a, a, _MM_SHUFFLE(0, 2, 1, 0)), wa0),
                                     _mm_mul_ps(_mm_shuffle_ps(b, b, _MM_SHUFFLE(0, 2, 1, 0)), wb0));
        const __m128 r1 = _mm_add_ps(_mm_mul_ps(_mm_shuffle_ps(a, a, _MM_SHUFFLE(1, 0, 2, 1)), wa1),
                                     _mm_mul_ps(_mm_shuffle_ps(b, b, _MM_SHUFFLE(1, 0, 2, 1)), wb1));
        const __m128 r2 = _mm_add_ps(_mm_mul_ps(_mm_shuffle_ps(a, a, _MM_SHUFFLE(2, 1, 0, 2)), wa2),
                                     _mm_mul_ps(_mm_shuffle_ps(b, b, _MM_SHUFFLE(2, 1, 0, 2)), wb2));
        *o0 = _mm_cvtps_epi32(r0);
        *o1 = _mm_cvtps_epi32(r1);
        *o2 = _mm_cvtps_epi32(r2);
      };
      // Loads read 4 floats at 3j + 3: the last interval with a full load is j = lw - 3.
      int j = 0;
      for (; j + 2 <= reduced_w - 2; j += 2) {
        __m128i p[6];
        interval(src + 3 * j, &p[0], &p[1], &p[2]);
        interval(src + 3 * j + 3, &p[3], &p[4], &p[5]);
        std::int16_t* o = dst + 3 * (4 * j + 2);
        _mm_storeu_si128(reinterpret_cast<__m128i*>(o), _mm_packs_epi32(p[0], p[1]));
        _mm_storeu_si128(reinterpret_cast<__m128i*>(o + 8), _mm_packs_epi32(p[2], p[3]));
        _mm_storeu_si128(reinterpret_cast<__m128i*>(o + 16), _mm_packs_epi32(p[4], p[5]));
      }
      x = 4 * j + 2;
    }
#endif
    for (; x < width; ++x) {
      const float* a = src + hinterp_off0[x];
      const float* b = src + hinterp_off1[x];
      const float t = hinterp_w1[x] * (1.0f / 256.0f);
      for (int c = 0; c < 3; ++c)
        dst[3 * x + c] = static_cast<std::int16_t>(4.0f * (a[c] + (b[c] - a[c]) * t) + 0.5f);
    }
  }
  out->create(height, width, CV_8UC3);
  static const std::int8_t kZeros[4096 * 3] = {};
  for (int y = 0; y < height; ++y) {
    const std::int16_t* h0 = &sc->wide_rows[static_cast<std::size_t>(vinterp_row0[y]) * rowb];
    const std::int16_t* h1 = &sc->wide_rows[static_cast<std::size_t>(vinterp_row1[y]) * rowb];
    const std::int16_t w1 = vinterp_w1[y], w0 = static_cast<std::int16_t>(16 - w1);
    const std::int8_t* nz = noisy ? noise_row(y) : kZeros;
    std::uint8_t* dst = out->ptr<std::uint8_t>(y);
    const int b = VerticalRow(use_avx2, h0, h1, w0, w1, nz, dst, rowb);
    for (int k = b; k < rowb; ++k) {
      const int v = (h0[k] * w0 + h1[k] * w1 + nz[k] * 64 + 32) >> 6;
      dst[k] = static_cast<std::uint8_t>(std::clamp(v, 0, 255));
    }
  }

  // 4. Which pixels to ray-cast: small objects' rectangles and disagreeing cells.
  const std::size_t npx = static_cast<std::size_t>(width) * height;
  if (sc->marks.size() != npx) sc->marks.assign(npx, 0);
  sc->pixel_id.resize(npx);
  sc->marks_x0.assign(height, width);
  sc->marks_x1.assign(height, 0);
  auto mark_rect = [&](int x0, int y0, int x1, int y1, std::uint8_t bit) {
    for (int y = y0; y < y1; ++y) {
      std::uint8_t* n = &sc->marks[static_cast<std::size_t>(y) * width];
      for (int x = x0; x < x1; ++x) n[x] |= bit;
      sc->marks_x0[y] = std::min(sc->marks_x0[y], x0);
      sc->marks_x1[y] = std::max(sc->marks_x1[y], x1);
    }
  };
  // Culling blocks: the small objects of a tile that may reach each of its blocks' rays;
  // only the parts of the objects' rectangles in such blocks are ray-cast.
  sc->block_small.assign(static_cast<std::size_t>(blocks_x) * blocks_y, 0);
  {
    constexpr int bpt = kTile / kBlock;
    const V3* ba = block_axis[cam].data();
    const float* bs = block_spread[cam].data();
    for (int ty = 0; ty < tiles_y; ++ty)
      for (int tx = 0; tx < tiles_x; ++tx) {
        const std::uint64_t m = f.tile_small[static_cast<std::size_t>(ty) * tiles_x + tx];
        if (!m) continue;
        for (int by = ty * bpt; by < std::min(blocks_y, (ty + 1) * bpt); ++by)
          for (int bx = tx * bpt; bx < std::min(blocks_x, (tx + 1) * bpt); ++bx) {
            const std::size_t b = static_cast<std::size_t>(by) * blocks_x + bx;
            std::uint64_t bm = 0;
            for (std::uint64_t mm = m; mm; mm &= mm - 1) {
              const int k = __builtin_ctzll(mm);
              if (BlockMayReach(f.small[k], ba[b], bs[b])) bm |= std::uint64_t{1} << k;
            }
            sc->block_small[b] = bm;
          }
      }
  }
  for (const auto& kr : f.small_rects) {
    const cv::Rect& r = kr.second;
    const std::uint64_t bit = std::uint64_t{1} << kr.first;
    const int rx1 = r.x + r.width, ry1 = r.y + r.height;
    for (int by = r.y / kBlock; by <= (ry1 - 1) / kBlock; ++by) {
      const std::uint64_t* bm = &sc->block_small[static_cast<std::size_t>(by) * blocks_x];
      const int y0 = std::max(r.y, by * kBlock), y1 = std::min(ry1, (by + 1) * kBlock);
      for (int bx = r.x / kBlock; bx <= (rx1 - 1) / kBlock; ++bx) {
        if (!(bm[bx] & bit)) continue;
        int bx1 = bx + 1;  // a run of blocks that may see the object
        while (bx1 <= (rx1 - 1) / kBlock && (bm[bx1] & bit)) ++bx1;
        mark_rect(std::max(r.x, bx * kBlock), y0, std::min(rx1, bx1 * kBlock), y1, kNeedSmall);
        bx = bx1;
      }
    }
  }
  for (int ci = 0; ci < eh; ++ci)
    for (int cj = 0; cj < ew; ++cj)
      if (sc->cell_differs[static_cast<std::size_t>(ci) * ew + cj] && cell_px0[cj] < cell_px1[cj] &&
          cell_py0[ci] < cell_py1[ci])
        mark_rect(cell_px0[cj], cell_py0[ci], cell_px1[cj], cell_py1[ci], kNeedFull);

  // 5. Ray-cast the marked pixels. Background: in agreeing cells the interpolated value;
  // in disagreeing cells the object hit decides which samples to interpolate (shaded
  // afresh when none of them saw it). Small objects: exact hits plus analytic edge
  // coverage, composited over what is behind them.
  const RayEntry* fr = rays[cam].data();
  const float fxp = static_cast<float>(rig.camera(geometry::kSides[cam]).intrinsics().fx);
  // Colour of the background object `bh` (or the pool) at (u, v): the reduced samples that
  // saw the same object, interpolated; shaded afresh when none did.
  auto same_id_colour = [&](const BoxHit& bh, const V3& d, float vig, float u, float v) -> V3 {
    const std::uint8_t id = bh.t < kNoHit ? bh.id : std::uint8_t{kIdPool};
    const float su = std::clamp((u + 0.5f) / background_scale - 0.5f, 0.f, static_cast<float>(reduced_w - 1));
    const float sv = std::clamp((v + 0.5f) / background_scale - 0.5f, 0.f, static_cast<float>(reduced_h - 1));
    const int j0 = std::min(static_cast<int>(su), std::max(0, reduced_w - 2)), j1 = std::min(j0 + 1, reduced_w - 1);
    const int i0 = std::min(static_cast<int>(sv), std::max(0, reduced_h - 2)), i1 = std::min(i0 + 1, reduced_h - 1);
    const float a = su - j0, b = sv - i0;
    const int ii[4] = {i0, i0, i1, i1}, jj[4] = {j0, j1, j0, j1};
    const float ww[4] = {(1 - a) * (1 - b), a * (1 - b), (1 - a) * b, a * b};
    V3 acc(0, 0, 0);
    float wsum = 0.f;
    for (int q = 0; q < 4; ++q) {
      const std::size_t k = static_cast<std::size_t>(ii[q]) * reduced_w + jj[q];
      if (sc->reduced_id[k] != id) continue;
      const float* p = &sc->reduced_bgr[3 * k];
      acc += V3(p[0], p[1], p[2]) * (ww[q] + 1e-4f);
      wsum += ww[q] + 1e-4f;
    }
    if (wsum > 0.f) return acc * (1.0f / wsum);
    return (bh.t < kNoHit ? ShadeBox(f, d, bh) : TracePool(f, d)) * vig;
  };
  // The background (pool or box) along ray d at pixel (x, y): colour and id.
  // `may_occlude`: the boxes that can be in front of the small object in question (the
  // depth test in agreeing cells).
  auto background = [&](const V3& d, float vig, int x, int y, float u, float v, bool full,
                        std::uint8_t* id_out, float* t_out, unsigned may_occlude = 3u) -> V3 {
    if (!full) {
      const std::uint8_t bg = lid(sample_row[y], sample_col[x]);
      *id_out = bg;
      *t_out = kNoHit;
      const unsigned bit = bg == kIdPool ? 0u : (bg >= kIdPlate ? 2u : 1u);
      if (bit & may_occlude) {
        BoxHit bh;
        TraceBoxes(f, d, bit, &bh);
        *t_out = bh.t;
      }
      return BackgroundAt(*sc, u, v);
    }
    // Only the boxes that the cell's samples saw (ids 1..7 block, 8..13 plate).
    const std::size_t xw = static_cast<std::size_t>(reduced_w) + 2;
    const std::uint8_t* e0 = &sc->reduced_id_ext[static_cast<std::size_t>(sample_row[y] + 1) * xw + (sample_col[x] + 1)];
    unsigned bits = 0;
    for (const std::uint8_t id : {e0[0], e0[1], e0[xw], e0[xw + 1]})
      bits |= id == kIdPool ? 0u : (id >= kIdPlate ? 2u : 1u);
    BoxHit bh;
    if (bits) TraceBoxes(f, d, bits, &bh);
    *id_out = bh.t < kNoHit ? bh.id : std::uint8_t{kIdPool};
    *t_out = bh.t;
    return same_id_colour(bh, d, vig, u, v);
  };
  struct SmallSample {
    int k;
    float depth, cov, t, s;
    bool hit;
  };
  // Small objects along d with their coverage of the pixel: returns how many (<= 8).
  auto small_query = [&](const V3& d, std::uint64_t mask, SmallSample* found) {
    int n = 0;
    while (mask && n < 8) {
      const int k = __builtin_ctzll(mask);
      mask &= mask - 1;
      const SmallObject& ob = f.small[k];
      SmallSample q{k, kNoHit, 0.f, kNoHit, 0.f, false};
      if (ob.kind == SmallObject::Kind::kSphere) {
        const float b = Dot(d, ob.c);
        if (b <= 0.f) continue;
        const float perp2 = std::max(0.f, ob.c2 - b * b);
        if (perp2 >= ob.reach2) continue;  // more than a pixel outside the silhouette
        const float perp = std::sqrt(perp2);
        q.cov = std::clamp(0.5f - (perp - ob.r) * ob.kappa, 0.f, 1.f);
        q.depth = b;
        q.t = b;
        if (perp < ob.r) {
          const float t = b - std::sqrt(ob.r * ob.r - perp2);
          if (t > 0.f) {
            q.t = q.depth = t;
            q.hit = true;
          }
        }
      } else {
        const Cylinder& k2 = ob.cyl;
        const float du = Dot(d, k2.u);
        const float n2 = 1.f - du * du;
        if (n2 < 1e-8f) continue;
        const float db = Dot(d, k2.b);
        const float inv_n2 = 1.f / n2;
        const float tc = (db - du * k2.bu) * inv_n2;   // closest approach along the ray
        if (tc <= 0.f) continue;
        const float sc2 = (db * du - k2.bu) * inv_n2;  // ... and along the axis
        const V3 q3 = d * tc - (k2.b + k2.u * sc2);
        const float perp2 = Dot(q3, q3);
        const float reach = k2.r + tc / fxp;  // a pixel beyond the radius at that distance
        if (perp2 >= reach * reach) continue;
        const float perp = std::sqrt(perp2);
        if (sc2 >= 0.f && sc2 <= k2.len) q.cov = std::clamp(0.5f - (perp - k2.r) * (fxp / tc), 0.f, 1.f);
        q.depth = q.t = tc;
        q.s = std::clamp(sc2, 0.f, k2.len);
        if (perp < k2.r) {
          // Distance to the axis grows as sqrt(perp² + n2 (t - tc)²).
          const float t = tc - std::sqrt((k2.r * k2.r - perp2) * inv_n2);
          const float sh = t * du - k2.bu;
          if (t > 0.f && sh >= 0.f && sh <= k2.len) {
            q.t = q.depth = t;
            q.s = sh;
            q.hit = true;
            q.cov = std::max(q.cov, 0.5f);
          }
        }
      }
      if (q.cov > 0.f || q.hit) found[n++] = q;
    }
    return n;
  };
  auto shade_small = [&](const V3& d, const SmallSample& q) -> V3 {
    if (q.hit) return ShadeSmall(f, d, q.t, q.k, q.s);
    // Just outside the silhouette: shade the limb at the closest approach.
    const SmallObject& ob = f.small[q.k];
    const V3 p = d * q.t;
    const V3 axis = ob.kind == SmallObject::Kind::kSphere ? ob.c : ob.cyl.b + ob.cyl.u * q.s;
    const V3 n = Normalized(p - axis);
    return ShadeC(f, d, q.t, n, ob.albedo, ob.spec, 1.f, false);
  };
  auto write = [&](int x, int y, const V3& c) {
    std::uint8_t* p = out->ptr<std::uint8_t>(y) + 3 * x;
    const std::int8_t* nz = noisy ? noise_row(y) + 3 * x : nullptr;
    p[0] = Sat8(c.x + (nz ? nz[0] : 0));
    p[1] = Sat8(c.y + (nz ? nz[1] : 0));
    p[2] = Sat8(c.z + (nz ? nz[2] : 0));
  };
  // One marked pixel: the small objects along its ray (`mask`), composited over the
  // background.
  auto cast = [&](int x, int y, bool full, std::uint64_t mask) {
    std::uint8_t* ids = &sc->pixel_id[static_cast<std::size_t>(y) * width];
    const RayEntry& re = fr[static_cast<std::size_t>(y) * width + x];
    SmallSample qs[8];
    const int nq = mask ? small_query(re.d, mask, qs) : 0;
    if (nq == 0) {
      std::uint8_t id;
      float tb;
      if (!full) {
        ids[x] = lid(sample_row[y], sample_col[x]);
        return;  // the interpolated background stays
      }
      write(x, y, background(re.d, re.vig, x, y, float(x), float(y), true, &id, &tb));
      ids[x] = id;
      return;
    }
    int front = 0;
    for (int i = 1; i < nq; ++i)
      if (qs[i].depth < qs[front].depth) front = i;
    const SmallSample& q = qs[front];
    // The background matters when a box may be in front or the object covers partly.
    std::uint8_t bid = lid(sample_row[y], sample_col[x]);
    float tb = kNoHit;
    V3 bg;
    const unsigned may = f.small[q.k].occluders;
    const unsigned bid_bit = bid == kIdPool ? 0u : (bid >= kIdPlate ? 2u : 1u);
    const bool need_bg = full || (bid_bit & may) || q.cov < 1.f;
    if (need_bg) bg = background(re.d, re.vig, x, y, float(x), float(y), full, &bid, &tb, may);
    if (tb < q.depth) {  // a box in front of the small object
      ids[x] = bid;
      if (full) write(x, y, bg);
      return;
    }
    sc->marks[static_cast<std::size_t>(y) * width + x] |= kHasSmall;
    const V3 cf = shade_small(re.d, q) * re.vig;
    V3 c = cf;
    if (q.cov < 1.f) {
      // What the pixel sees beside the object: the nearest other hit, or the background.
      int second = -1;
      for (int i = 0; i < nq; ++i)
        if (i != front && qs[i].hit && qs[i].t < tb && (second < 0 || qs[i].t < qs[second].t)) second = i;
      const V3 behind = second >= 0 ? shade_small(re.d, qs[second]) * re.vig : bg;
      c = behind + (cf - behind) * q.cov;
      ids[x] = q.cov >= 0.5f ? f.small[q.k].id : (second >= 0 ? f.small[qs[second].k].id : bid);
    } else {
      ids[x] = f.small[q.k].id;
    }
    write(x, y, c);
  };
  // The rays of pixels x0 .. x0 + 7 of a row (`rr`) into lane arrays; lanes past the row's
  // end get its last ray (unused).
  auto lane_rays = [&](const RayEntry* rr, int x0, float* dx, float* dy, float* dz) {
    for (int i = 0; i < 8; ++i) {
      const RayEntry& re = rr[std::min(x0 + i, width - 1)];
      dx[i] = re.d.x, dy[i] = re.d.y, dz[i] = re.d.z;
    }
  };
  // `cast` for the lanes of `sl` (pixels x0.., row y; mask 0: not in the batch) that see
  // small objects over the interpolated background only, with the query and the shading
  // 8 lanes at a time; lanes where a box may be in front, where a second small object
  // shows beside the front one, or with more than 8 objects go through `cast` itself.
  auto small_lanes = [&](int x0, int y, SmallLanes* sl) {
#if defined(__x86_64__) && defined(__GNUC__)
    const RayEntry* rr = fr + static_cast<std::size_t>(y) * width;
    lane_rays(rr, x0, sl->dx, sl->dy, sl->dz);
    SmallQueryAvx2(f.small.data(), fxp, sl);
    std::uint8_t* ids = &sc->pixel_id[static_cast<std::size_t>(y) * width];
    unsigned shade = 0;
    int first = -1;
    for (int i = 0; i < 8; ++i) {
      if (!sl->mask[i]) continue;
      const int x = x0 + i;
      if (sl->nfound[i] == 0) {
        ids[x] = lid(sample_row[y], sample_col[x]);
        continue;
      }
      const SmallObject& ob = f.small[sl->front[i]];
      const std::uint8_t bid = lid(sample_row[y], sample_col[x]);
      const unsigned bid_bit = bid == kIdPool ? 0u : (bid >= kIdPlate ? 2u : 1u);
      const bool hit = sl->hit[i] != 0;
      if (sl->nfound[i] > 8 || (sl->cov[i] < 1.f && sl->nhit[i] > (hit ? 1 : 0))) {
        cast(x, y, false, sl->mask[i]);
        continue;
      }
      const V3 d(sl->dx[i], sl->dy[i], sl->dz[i]);
      if (bid_bit & ob.occluders) {  // `background`'s depth test: a box in front?
        BoxHit bh;
        TraceBoxes(f, d, bid_bit, &bh);
        if (bh.t < sl->depth[i]) {
          ids[x] = bid;
          continue;
        }
      }
      // shade_small's normal.
      const V3 p = d * sl->t[i];
      const bool sphere = ob.kind == SmallObject::Kind::kSphere;
      V3 n;
      if (hit) {
        n = sphere ? (p - ob.c) * (1.0f / ob.r) : internal::CylinderNormal(p, ob.cyl, sl->s[i]);
        if (Dot(n, d) > 0.f) n = -n;
      } else {
        n = Normalized(p - (sphere ? ob.c : ob.cyl.b + ob.cyl.u * sl->s[i]));
      }
      sl->nx[i] = n.x;
      sl->ny[i] = n.y;
      sl->nz[i] = n.z;
      sl->ab[i] = ob.albedo.x;
      sl->ag[i] = ob.albedo.y;
      sl->ar[i] = ob.albedo.z;
      sl->spec[i] = ob.spec;
      shade |= 1u << i;
      if (first < 0) first = i;
    }
    if (!shade) return;
    for (int i = 0; i < 8; ++i)
      if (!(shade & (1u << i))) sl->CopyShadeInputs(i, first);
    ShadeAvx2(shade_k, sl);
    for (unsigned m = shade; m; m &= m - 1) {
      const int i = __builtin_ctz(m);
      const int x = x0 + i;
      const SmallObject& ob = f.small[sl->front[i]];
      const V3 cf = V3(sl->cb[i], sl->cg[i], sl->cr[i]) * rr[x].vig;
      V3 c = cf;
      if (sl->cov[i] < 1.f) {
        const V3 behind = BackgroundAt(*sc, float(x), float(y));
        c = behind + (cf - behind) * sl->cov[i];
        ids[x] = sl->cov[i] >= 0.5f ? ob.id : lid(sample_row[y], sample_col[x]);
      } else {
        ids[x] = ob.id;
      }
      sc->marks[static_cast<std::size_t>(y) * width + x] |= kHasSmall;
      write(x, y, c);
    }
#else
    for (int i = 0; i < 8; ++i)
      if (sl->mask[i]) cast(x0 + i, y, false, sl->mask[i]);
#endif
  };
  // `cast` of full-resolution background pixels that no small object reaches (lanes of `bl`
  // with bits >= 0), their boxes traced 8 at a time; rays into the hole go through `cast`.
  BoxLanes full_lanes;
  const std::size_t xw_ext = static_cast<std::size_t>(reduced_w) + 2;
  V3 face_n[6];
  for (int k = 0; k < 6; ++k) face_n[k] = f.R_CM * internal::BoxFaceNormal(k);
#if defined(__x86_64__) && defined(__GNUC__)
  const BoxConsts trace_k{f.R_MC, f.o_M, block.lo, block.hi, plate.lo, plate.hi, hole_y, hole_z, hole_r};
#endif
  auto full_box_lanes = [&](int x0, int y, BoxLanes* bl) {
#if defined(__x86_64__) && defined(__GNUC__)
    const RayEntry* rr = fr + static_cast<std::size_t>(y) * width;
    lane_rays(rr, x0, bl->dx, bl->dy, bl->dz);
    TraceBoxesAvx2(trace_k, bl);
    std::uint8_t* ids = &sc->pixel_id[static_cast<std::size_t>(y) * width];
    for (int i = 0; i < 8; ++i) {
      if (bl->bits[i] < 0) continue;
      const int x = x0 + i;
      if (bl->hole[i]) {
        cast(x, y, true, 0);
        continue;
      }
      BoxHit bh;
      if (bl->which[i]) {
        const bool is_block = bl->which[i] == 1;
        bh.t = bl->t[i];
        bh.n_C = face_n[bl->face[i]];
        bh.albedo = is_block ? block.albedo : plate.albedo;
        bh.id = static_cast<std::uint8_t>((is_block ? kIdBlock : kIdPlate) + bl->face[i]);
        bh.ao = 1.f;
        bh.in_hole = false;
      }
      const RayEntry& re = rr[x];
      write(x, y, same_id_colour(bh, re.d, re.vig, float(x), float(y)));
      ids[x] = bh.t < kNoHit ? bh.id : std::uint8_t{kIdPool};
    }
#else
    for (int i = 0; i < 8; ++i)
      if (bl->bits[i] >= 0) cast(x0 + i, y, true, 0);
#endif
  };
  // Every marked pixel, row by row (full_px stays row-major). With AVX2, the pixels of an
  // 8-pixel group that need only small objects over the interpolated background go through
  // SmallLanesAvx2 together (the same operations as `cast`, so the same values); the
  // others, and the lanes it hands back, through `cast`.
  long detail = 0;
  sc->full_pixels.clear();
  for (int y = 0; y < height; ++y) {
    const std::uint8_t* n = &sc->marks[static_cast<std::size_t>(y) * width];
    const std::uint64_t* brow = &sc->block_small[static_cast<std::size_t>(y / kBlock) * blocks_x];
    const std::uint64_t rmask = f.row_small[y];
    std::uint8_t* ids = &sc->pixel_id[static_cast<std::size_t>(y) * width];
    const int x_end = sc->marks_x1[y];
    for (int x0 = sc->marks_x0[y] & ~7; x0 < x_end; x0 += 8) {
      const int lanes = std::min(8, x_end - x0);
      if (lanes == 8) {
        std::uint64_t eight;
        std::memcpy(&eight, n + x0, 8);
        if (eight == 0) continue;
      }
      SmallLanes sl;
      int nvec = 0, nfull = 0;
      for (int i = 0; i < lanes; ++i) {
        const int x = x0 + i;
        sl.mask[i] = 0;
        full_lanes.bits[i] = -1;
        if (!n[x]) continue;
        ++detail;
        const bool full = (n[x] & kNeedFull) != 0;
        const std::uint64_t mask = brow[x / kBlock] & rmask & f.col_small[x];
        if (full) {
          sc->full_pixels.push_back(y * width + x);
          if (mask || !use_avx2) {
            cast(x, y, true, mask);
            continue;
          }
          // `background`'s boxes: those that the cell's samples saw.
          const std::uint8_t* e0 = &sc->reduced_id_ext[static_cast<std::size_t>(sample_row[y] + 1) * xw_ext + (sample_col[x] + 1)];
          unsigned bits = 0;
          for (const std::uint8_t id : {e0[0], e0[1], e0[xw_ext], e0[xw_ext + 1]})
            bits |= id == kIdPool ? 0u : (id >= kIdPlate ? 2u : 1u);
          full_lanes.bits[i] = static_cast<std::int32_t>(bits);
          ++nfull;
        } else if (!mask) {
          ids[x] = lid(sample_row[y], sample_col[x]);
        } else {
          sl.mask[i] = mask;
          ++nvec;
        }
      }
      if (nfull) {
        for (int i = lanes; i < 8; ++i) full_lanes.bits[i] = -1;
        full_box_lanes(x0, y, &full_lanes);
      }
      if (!nvec) continue;
      for (int i = lanes; i < 8; ++i) sl.mask[i] = 0;
      if (!use_avx2 || nvec < 2) {
        for (int i = 0; i < 8; ++i)
          if (sl.mask[i]) cast(x0 + i, y, false, sl.mask[i]);
        continue;
      }
      small_lanes(x0, y, &sl);
    }
  }
  if (st) st->detail_pixels += detail;

  // 6. Antialias the edges between background objects (box faces, hole, pool) in the
  // disagreeing cells: supersampled, or (supersample = 1) blended with the neighbours
  // across the edge. Small objects' edges are already antialiased analytically.
  const int ss = options.supersample;
  long edges = 0;
  {
    // Both pixels of a differing pair in disagreeing cells; pixels with a small object
    // keep their (already antialiased) colour.
    auto is_edge = [&](std::size_t i, std::size_t j) {
      return (sc->marks[i] & kNeedFull) && (sc->marks[j] & kNeedFull) && sc->pixel_id[i] != sc->pixel_id[j];
    };
    auto mark_edge = [&](std::size_t i) {
      if (!(sc->marks[i] & kHasSmall)) sc->marks[i] |= kNeedEdge;
    };
    for (const std::int32_t px : sc->full_pixels) {
      const int y = px / width, x = px - y * width;
      const std::size_t i = static_cast<std::size_t>(px);
      if (x + 1 < width && is_edge(i, i + 1)) {
        mark_edge(i);
        mark_edge(i + 1);
      }
      if (y + 1 < height && is_edge(i, i + width)) {
        mark_edge(i);
        mark_edge(i + width);
      }
    }
    const float inv_n = 1.0f / (ss * ss);
    sc->edge_pixels.clear();
    for (std::size_t e = 0; ss > 1 && e < sc->full_pixels.size(); ++e) {
      const int y = sc->full_pixels[e] / width, x = sc->full_pixels[e] - y * width;
      {
        if (!(sc->marks[sc->full_pixels[e]] & kNeedEdge)) continue;
        ++edges;
        const float vig = fr[static_cast<std::size_t>(y) * width + x].vig;
        const std::size_t tile = static_cast<std::size_t>(y / kTile) * tiles_x + x / kTile;
        // Which object each sub-ray sees; each distinct one coloured once.
        struct Slot {
          BoxHit bh;
          V3 d;
          int count;
        } slots[4];
        int nslots = 0;
        for (int sy = 0; sy < ss; ++sy) {
          for (int sx = 0; sx < ss; ++sx) {
            const RayEntry re = RayAt(cam, x - 0.5f + (sx + 0.5f) / ss, y - 0.5f + (sy + 0.5f) / ss);
            BoxHit bh;
            if (f.tile_big[tile]) TraceBoxes(f, re.d, f.tile_big[tile], &bh);
            int i = 0;
            while (i < nslots && slots[i].bh.id != bh.id) ++i;
            if (i == nslots) {
              if (nslots == 4) i = 3;
              else slots[nslots++] = Slot{bh, re.d, 0};
            }
            ++slots[i].count;
          }
        }
        V3 c(0, 0, 0);
        for (int i = 0; i < nslots; ++i)
          c += same_id_colour(slots[i].bh, slots[i].d, vig, float(x), float(y)) * float(slots[i].count);
        write(x, y, c * inv_n);
      }
    }
    if (ss == 1) {
      for (const std::int32_t px : sc->full_pixels)
        if (sc->marks[px] & kNeedEdge) sc->edge_pixels.emplace_back(px % width, px / width);
      // 70 % own colour, 30 % the mean of the 4-neighbours with another id.
      sc->edge_colours.resize(sc->edge_pixels.size());
      for (std::size_t e = 0; e < sc->edge_pixels.size(); ++e) {
        const int x = sc->edge_pixels[e].first, y = sc->edge_pixels[e].second;
        const std::size_t i = static_cast<std::size_t>(y) * width + x;
        const cv::Vec3b own = out->at<cv::Vec3b>(y, x);
        int acc[3] = {0, 0, 0}, cnt = 0;
        const int dx[4] = {-1, 1, 0, 0}, dy[4] = {0, 0, -1, 1};
        for (int q = 0; q < 4; ++q) {
          const int xn = x + dx[q], yn = y + dy[q];
          if (xn < 0 || yn < 0 || xn >= width || yn >= height) continue;
          const std::size_t j = static_cast<std::size_t>(yn) * width + xn;
          if (!(sc->marks[j] & kNeedFull) || sc->pixel_id[j] == sc->pixel_id[i]) continue;
          const cv::Vec3b& v = out->at<cv::Vec3b>(yn, xn);
          for (int c = 0; c < 3; ++c) acc[c] += v[c];
          ++cnt;
        }
        cv::Vec3b blended = own;
        // (7 cnt own + 3 acc + 5 cnt) / (10 cnt), with constant divisors.
        auto blend = [&](auto div) {
          for (int c = 0; c < 3; ++c)
            blended[c] = static_cast<std::uint8_t>((7 * cnt * own[c] + 3 * acc[c] + 5 * cnt) / div);
        };
        switch (cnt) {
          case 1: blend(10); break;
          case 2: blend(20); break;
          case 3: blend(30); break;
          case 4: blend(40); break;
          default: break;
        }
        sc->edge_colours[e] = blended;
      }
      for (std::size_t e = 0; e < sc->edge_pixels.size(); ++e)
        out->at<cv::Vec3b>(sc->edge_pixels[e].second, sc->edge_pixels[e].first) = sc->edge_colours[e];
      edges += static_cast<long>(sc->edge_pixels.size());
    }
  }
  if (st) st->supersampled_pixels += edges;

  // Reset the marks (only where set).
  for (int y = 0; y < height; ++y)
    if (sc->marks_x1[y] > sc->marks_x0[y])
      std::fill(&sc->marks[static_cast<std::size_t>(y) * width + sc->marks_x0[y]],
                &sc->marks[static_cast<std::size_t>(y) * width + sc->marks_x1[y]], 0);

  // 7. Bubbles, composited over everything: reflective rim (total internal reflection
  // beyond the critical angle), demagnified and whitened view through the middle.
  const auto& camera = rig.camera(geometry::kSides[cam]);
  long bubble_px = 0;
  for (const Bubble& b : fe.bubbles) {
    const Vec3 c_C = rig.C_T_H(geometry::kSides[cam]) * b.center_H;
    const double r = b.radius_m;
    if (!(r > 0.0) || c_C.z() <= r + kNear) continue;
    const cv::Rect rect = SphereRect(camera, view_cone[cam], c_C, r);
    if (rect.area() <= 0) continue;
    const auto cpx = camera.Project(c_C);
    if (!cpx) continue;
    constexpr float kDemag = 2.0f;
    const float ucx = static_cast<float>(cpx->x()), ucy = static_cast<float>(cpx->y());
    // Source region, copied before writing: the bubble's own pixels (what it is blended
    // over) and the magnified region its refracted view comes from. The two differ when the
    // bubble's centre lies outside the image and its rectangle is clipped: the refracted
    // region can then end before the visible part does.
    const int sx0 = std::clamp(std::min(rect.x, static_cast<int>(std::floor(ucx + (rect.x - ucx) * kDemag)) - 1), 0, width - 1);
    const int sy0 = std::clamp(std::min(rect.y, static_cast<int>(std::floor(ucy + (rect.y - ucy) * kDemag)) - 1), 0, height - 1);
    const int sx1 = std::clamp(std::max(rect.x + rect.width, static_cast<int>(std::ceil(ucx + (rect.x + rect.width - ucx) * kDemag)) + 1), 1, width);
    const int sy1 = std::clamp(std::max(rect.y + rect.height, static_cast<int>(std::ceil(ucy + (rect.y + rect.height - ucy) * kDemag)) + 1), 1, height);
    const cv::Rect src_rect(sx0, sy0, sx1 - sx0, sy1 - sy0);
    (*out)(src_rect).copyTo(sc->bubble_src);
    auto clean = [&](int x, int y) {  // pixel without its noise, from the copy
      const std::uint8_t* p = sc->bubble_src.ptr<std::uint8_t>(y - sy0) + 3 * (x - sx0);
      const std::int8_t* nz = noisy ? noise_row(y) + 3 * x : nullptr;
      return V3(p[0] - (nz ? nz[0] : 0), p[1] - (nz ? nz[1] : 0), p[2] - (nz ? nz[2] : 0));
    };
    const V3 c = V3::From(c_C);
    const float cn = std::sqrt(Dot(c, c));
    const float rf = static_cast<float>(r);
    const float cone = std::asin(std::min(1.f, rf / cn));
    for (int y = rect.y; y < rect.y + rect.height; ++y) {
      for (int x = rect.x; x < rect.x + rect.width; ++x) {
        const V3 d = fr[static_cast<std::size_t>(y) * width + x].d;
        const float bq = Dot(d, c);
        if (bq <= 0.f) continue;
        const float perp2 = std::max(0.f, cn * cn - bq * bq);
        const float theta = std::asin(std::min(1.f, std::sqrt(perp2) / cn));
        const float cov = std::clamp(0.5f - (theta - cone) * fxp, 0.f, 1.f);
        if (cov <= 0.f) continue;
        ++bubble_px;
        const float rho = std::min(1.f, std::sqrt(perp2) / rf);  // sin of incidence
        const float th = bq - std::sqrt(std::max(0.f, rf * rf - perp2));
        const V3 nrm = (d * th - c) * (1.f / rf);
        V3 rd = d - nrm * (2.f * Dot(d, nrm));
        const V3 rW = f.R_WC * rd;
        const float up = -rW.z;
        V3 env = up > 0.f ? f.env_side + (f.env_up - f.env_side) * std::min(1.f, up / 0.8f)
                          : f.env_side + (f.env_down - f.env_side) * std::min(1.f, -up / 0.8f);
        for (int k = 0; k < f.n_leds; ++k) {
          const V3 l = Normalized(f.led[k].pos_C - d * th);
          const float a = std::max(0.f, Dot(rd, l));
          const float a2 = a * a, a4 = a2 * a2, a8 = a4 * a4, a16 = a8 * a8, a32 = a16 * a16;
          env += f.led_bgr * (a32 * a32 * f.led_power * 4000.f);
        }
        float R = 1.f;
        const float s2t = rho * rho * kWaterIor * kWaterIor;
        if (s2t < 1.f) {
          const float m = 1.f - std::sqrt(1.f - s2t);
          R = 0.02f + 0.98f * m * m * m * m * m;
        }
        const int srcx = std::clamp(static_cast<int>(std::lround(ucx + (x - ucx) * kDemag)), sx0, sx1 - 1);
        const int srcy = std::clamp(static_cast<int>(std::lround(ucy + (y - ucy) * kDemag)), sy0, sy1 - 1);
        const V3 behind = clean(srcx, srcy);
        const V3 through = behind * 0.75f + f.env_up * 0.25f;
        const V3 col = env * R + through * (1.f - R);
        const V3 here = clean(x, y);
        write(x, y, here + (col - here) * cov);
      }
    }
  }
  if (st) st->bubble_pixels += bubble_px;
}

// ---------------------------------------------------------------------------------------
// Public
// ---------------------------------------------------------------------------------------

SceneRenderer::SceneRenderer(const geometry::StereoRig& rig, const world::World& world,
                             const SceneRenderOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("SceneRenderOptions: " + why);
  if (!world.IsValid(&why)) throw std::invalid_argument("World: " + why);
  for (int c = 0; c < 2; ++c)
    if (!rig.camera(geometry::kSides[c]).intrinsics().IsValid(&why))
      throw std::invalid_argument("StereoRig: " + why);
  if (rig.camera(Side::kLeft).width() != rig.camera(Side::kRight).width() ||
      rig.camera(Side::kLeft).height() != rig.camera(Side::kRight).height())
    throw std::invalid_argument("StereoRig: both cameras must have the same image size");
  if (rig.width() < 16 || rig.height() < 16 || rig.width() > 4096)
    throw std::invalid_argument("StereoRig: image width must be in 16..4096, height >= 16");
  impl_ = std::make_unique<Impl>(rig, world, options);
}

SceneRenderer::~SceneRenderer() = default;
SceneRenderer::SceneRenderer(SceneRenderer&&) noexcept = default;
SceneRenderer& SceneRenderer::operator=(SceneRenderer&&) noexcept = default;

const SceneRenderOptions& SceneRenderer::options() const { return impl_->options; }
void SceneRenderer::ForceSse2(bool on) { impl_->force_sse2 = on; }
bool SceneRenderer::UsesAvx2() const { return HasAvx2() && !impl_->force_sse2; }
const world::World& SceneRenderer::world() const { return impl_->world; }
const geometry::StereoRig& SceneRenderer::rig() const { return impl_->rig; }

Isometry3 SceneRenderer::VehiclePoseFor(const Isometry3& H_T_M) const {
  return impl_->world.station.W_T_M * H_T_M.inverse();
}

StereoImages SceneRenderer::Render(const Isometry3& W_T_H, const FrameEffects& effects,
                                   RenderStats* stats) const {
  StereoImages out;
  RenderInto(W_T_H, effects, &out, stats);
  return out;
}

void SceneRenderer::RenderInto(const Isometry3& W_T_H, const FrameEffects& effects,
                               StereoImages* out, RenderStats* stats) const {
  STEREODOCK_CHECK(out != nullptr);
  STEREODOCK_CHECK_MSG(static_cast<int>(effects.occluders.size()) <= kMaxOccluders,
                       "at most " << kMaxOccluders << " occluders per frame");
  thread_local Scratch scratch;
  thread_local CameraFrame frame;
  const Impl& im = *impl_;
  const V3* T = im.transmittance.data();
  if (effects.turbidity && std::clamp(*effects.turbidity, 0.0, 1.0) != im.options.water.turbidity) {
    const cv::Vec3d c = im.options.water.Attenuation(std::clamp(*effects.turbidity, 0.0, 1.0));
    if (scratch.turbid_attenuation != c || scratch.turbid_transmittance.empty()) {
      BuildTransmittance(c, &scratch.turbid_transmittance);
      scratch.turbid_attenuation = c;
    }
    T = scratch.turbid_transmittance.data();
  }
  for (int c = 0; c < 2; ++c) {
    im.BuildFrame(c, W_T_H, effects, T, &frame);
    im.RenderCamera(c, frame, effects, &scratch, &out->image[c], stats);
    ApplyCameraResponse(im.options.response[c], &out->image[c]);  // nothing at the default (linear)
  }
}

}  // namespace stereodock::render
