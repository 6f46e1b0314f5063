// The small objects at full resolution (part of stage 5, docs/rendering.md "Stages"): the
// marker's spheres, arms, hub and post, the stand, the rod and the occluders, spheres and
// capped cylinders with exact hits and analytic edge coverage. The scalar reference
// (SmallQuery, Cast: one pixel's objects composited over its background) and the AVX2 kernel
// for 8 pixels of a row (SmallQueryAvx2 with ShadeAvx2, CastSmallLanes: the same operations,
// so the same values; a lane it cannot finish goes back to Cast).
#include <algorithm>
#include <cmath>

#include "stereodock/render/camera_pass.h"

namespace stereodock::render {

using internal::Cylinder;
using internal::Dot;
using internal::kHasSmall;
using internal::kIdPool;
using internal::kNoHit;
using internal::Normalized;
using internal::SmallLanes;
using internal::SmallObject;

namespace {

#if defined(__x86_64__) && defined(__GNUC__)
using internal::Clamp8;
using internal::Dot8;
using internal::Max0;
using internal::Sel8;
using internal::Splat8;

// SmallQuery and Cast's choice of the front object, for the lanes' masks at once: per
// lane the front sample (first minimum of depth over the found samples, in object order),
// how many samples were found and how many of them hit.
STEREODOCK_AVX2 void SmallQueryAvx2(const SmallObject* small, float focal_px, SmallLanes* sl) {
  const __m256 zero = _mm256_setzero_ps(), one = Splat8(1.f), half = Splat8(0.5f);
  const __m256 dx = _mm256_load_ps(sl->dx), dy = _mm256_load_ps(sl->dy), dz = _mm256_load_ps(sl->dz);
  __m256 fdepth = zero, ft = zero, fs = zero, fcov = zero, fhit = zero, have = zero;
  __m256i fk = _mm256_set1_epi32(-1), nfound = _mm256_setzero_si256(), nhit = _mm256_setzero_si256();
  std::uint64_t any = 0;
  for (int i = 0; i < 8; ++i) any |= sl->mask[i];
  const __m256 vfxp = Splat8(focal_px);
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

inline int SceneRenderer::Impl::CameraPass::SmallQuery(const V3& d, std::uint64_t mask, SmallSample* found) const {
  int n = 0;
  while (mask && n < 8) {
    const int k = __builtin_ctzll(mask);
    mask &= mask - 1;
    const SmallObject& ob = f_.small[k];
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
      const Cylinder& cyl = ob.cyl;
      const float du = Dot(d, cyl.u);
      const float n2 = 1.f - du * du;
      if (n2 < 1e-8f) continue;
      const float db = Dot(d, cyl.b);
      const float inv_n2 = 1.f / n2;
      const float tc = (db - du * cyl.bu) * inv_n2;   // closest approach along the ray
      if (tc <= 0.f) continue;
      const float sc2 = (db * du - cyl.bu) * inv_n2;  // ... and along the axis
      const V3 q3 = d * tc - (cyl.b + cyl.u * sc2);
      const float perp2 = Dot(q3, q3);
      const float reach = cyl.r + tc / focal_px_;  // a pixel beyond the radius at that distance
      if (perp2 >= reach * reach) continue;
      const float perp = std::sqrt(perp2);
      if (sc2 >= 0.f && sc2 <= cyl.len) q.cov = std::clamp(0.5f - (perp - cyl.r) * (focal_px_ / tc), 0.f, 1.f);
      q.depth = q.t = tc;
      q.s = std::clamp(sc2, 0.f, cyl.len);
      if (perp < cyl.r) {
        // Distance to the axis grows as sqrt(perp² + n2 (t - tc)²).
        const float t = tc - std::sqrt((cyl.r * cyl.r - perp2) * inv_n2);
        const float sh = t * du - cyl.bu;
        if (t > 0.f && sh >= 0.f && sh <= cyl.len) {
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
}

inline V3 SceneRenderer::Impl::CameraPass::ShadeSmallSample(const V3& d, const SmallSample& q) const {
  if (q.hit) return im_.ShadeSmall(f_, d, q.t, q.k, q.s);
  // Just outside the silhouette: shade the limb at the closest approach.
  const SmallObject& ob = f_.small[q.k];
  const V3 p = d * q.t;
  const V3 axis = ob.kind == SmallObject::Kind::kSphere ? ob.c : ob.cyl.b + ob.cyl.u * q.s;
  const V3 n = Normalized(p - axis);
  return im_.ShadeC(f_, d, q.t, n, ob.albedo, ob.spec, 1.f, false);
}

inline V3 SceneRenderer::Impl::CameraPass::Background(const V3& d, float vig, int x, int y, bool full,
                                               std::uint8_t* id_out, float* t_out, unsigned may_occlude) const {
  // The background (pool or box) along ray d at pixel (x, y): colour, id and the box's
  // distance. `may_occlude`: the boxes that can be in front of the small object in question
  // (the depth test in agreeing cells).
  if (!full) {
    const std::uint8_t bg = ReducedIdOfPixel(x, y);
    *id_out = bg;
    *t_out = kNoHit;
    const unsigned bit = internal::BoxBitOf(bg);
    if (bit & may_occlude) {
      BoxHit bh;
      im_.TraceBoxes(f_, d, bit, &bh);
      *t_out = bh.t;
    }
    return im_.BackgroundAt(*sc_, float(x), float(y));
  }
  const unsigned bits = CellBoxBits(x, y);
  BoxHit bh;
  if (bits) im_.TraceBoxes(f_, d, bits, &bh);
  *id_out = bh.t < kNoHit ? bh.id : std::uint8_t{kIdPool};
  *t_out = bh.t;
  return SameIdColour(bh, d, vig, x, y);
}

void SceneRenderer::Impl::CameraPass::Cast(int x, int y, bool full, std::uint64_t mask) {
  std::uint8_t* ids = &sc_->pixel_id[static_cast<std::size_t>(y) * width_];
  const RayEntry& re = rays_[static_cast<std::size_t>(y) * width_ + x];
  SmallSample qs[8];
  const int nq = mask ? SmallQuery(re.d, mask, qs) : 0;
  if (nq == 0) {
    std::uint8_t id;
    float tb;
    if (!full) {
      ids[x] = ReducedIdOfPixel(x, y);
      return;  // the interpolated background stays
    }
    Write(x, y, Background(re.d, re.vig, x, y, true, &id, &tb));
    ids[x] = id;
    return;
  }
  int front = 0;
  for (int i = 1; i < nq; ++i)
    if (qs[i].depth < qs[front].depth) front = i;
  const SmallSample& q = qs[front];
  // The background matters when a box may be in front or the object covers partly.
  std::uint8_t bid = ReducedIdOfPixel(x, y);
  float tb = kNoHit;
  V3 bg;
  const unsigned may = f_.small[q.k].occluders;
  const bool need_bg = full || (internal::BoxBitOf(bid) & may) || q.cov < 1.f;
  if (need_bg) bg = Background(re.d, re.vig, x, y, full, &bid, &tb, may);
  if (tb < q.depth) {  // a box in front of the small object
    ids[x] = bid;
    if (full) Write(x, y, bg);
    return;
  }
  sc_->marks[static_cast<std::size_t>(y) * width_ + x] |= kHasSmall;
  const V3 cf = ShadeSmallSample(re.d, q) * re.vig;
  V3 c = cf;
  if (q.cov < 1.f) {
    // What the pixel sees beside the object: the nearest other hit, or the background.
    int second = -1;
    for (int i = 0; i < nq; ++i)
      if (i != front && qs[i].hit && qs[i].t < tb && (second < 0 || qs[i].t < qs[second].t)) second = i;
    const V3 behind = second >= 0 ? ShadeSmallSample(re.d, qs[second]) * re.vig : bg;
    c = behind + (cf - behind) * q.cov;
    ids[x] = q.cov >= 0.5f ? f_.small[q.k].id : (second >= 0 ? f_.small[qs[second].k].id : bid);
  } else {
    ids[x] = f_.small[q.k].id;
  }
  Write(x, y, c);
}

void SceneRenderer::Impl::CameraPass::CastSmallLanes(int x0, int y, SmallLanes* sl) {
  // Cast for the lanes of `sl` (pixels x0.., row y; mask 0: not in the batch) that see small
  // objects over the interpolated background only, with the query and the shading 8 lanes at
  // a time; lanes where a second small object shows beside the front one, or with more than 8
  // objects, go through Cast itself.
#if defined(__x86_64__) && defined(__GNUC__)
  const RayEntry* row = rays_ + static_cast<std::size_t>(y) * width_;
  LaneRays(x0, y, sl->dx, sl->dy, sl->dz);
  SmallQueryAvx2(f_.small.data(), focal_px_, sl);
  std::uint8_t* ids = &sc_->pixel_id[static_cast<std::size_t>(y) * width_];
  unsigned shade = 0;
  int first = -1;
  for (int i = 0; i < 8; ++i) {
    if (!sl->mask[i]) continue;
    const int x = x0 + i;
    if (sl->nfound[i] == 0) {
      ids[x] = ReducedIdOfPixel(x, y);
      continue;
    }
    const SmallObject& ob = f_.small[sl->front[i]];
    const std::uint8_t bid = ReducedIdOfPixel(x, y);
    const unsigned bid_bit = internal::BoxBitOf(bid);
    const bool hit = sl->hit[i] != 0;
    if (sl->nfound[i] > 8 || (sl->cov[i] < 1.f && sl->nhit[i] > (hit ? 1 : 0))) {
      Cast(x, y, false, sl->mask[i]);
      continue;
    }
    const V3 d(sl->dx[i], sl->dy[i], sl->dz[i]);
    if (bid_bit & ob.occluders) {  // Background's depth test: a box in front?
      BoxHit bh;
      im_.TraceBoxes(f_, d, bid_bit, &bh);
      if (bh.t < sl->depth[i]) {
        ids[x] = bid;
        continue;
      }
    }
    // ShadeSmallSample's normal.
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
  internal::ShadeAvx2(shade_k_, sl);
  for (unsigned m = shade; m; m &= m - 1) {
    const int i = __builtin_ctz(m);
    const int x = x0 + i;
    const SmallObject& ob = f_.small[sl->front[i]];
    const V3 cf = V3(sl->cb[i], sl->cg[i], sl->cr[i]) * row[x].vig;
    V3 c = cf;
    if (sl->cov[i] < 1.f) {
      const V3 behind = im_.BackgroundAt(*sc_, float(x), float(y));
      c = behind + (cf - behind) * sl->cov[i];
      ids[x] = sl->cov[i] >= 0.5f ? ob.id : ReducedIdOfPixel(x, y);
    } else {
      ids[x] = ob.id;
    }
    sc_->marks[static_cast<std::size_t>(y) * width_ + x] |= kHasSmall;
    Write(x, y, c);
  }
#else
  for (int i = 0; i < 8; ++i)
    if (sl->mask[i]) Cast(x0 + i, y, false, sl->mask[i]);
#endif
}

}  // namespace stereodock::render
