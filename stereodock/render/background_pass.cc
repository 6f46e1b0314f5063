// Stage 1 of a camera's image, the reduced background pass (docs/rendering.md "Code layout"): the
// pool along every reduced ray (PoolRow, pool_rays.cc), then the block and the plate in front
// of it in the culling tiles they may cover, their samples outside the hole shaded 8 at a time
// with AVX2 (ShadeAvx2: ShadeC's operations with spec 0 and ao 1, as ShadeBox shades every box
// face there, so the same values); and BackgroundAt, the reduced image read at a pixel.
#include <algorithm>

#include "stereodock/render/camera_pass.h"

namespace stereodock::render {

using internal::kIdPool;
using internal::kNoHit;
using internal::kTile;
using internal::SmallLanes;

// Box samples waiting to be shaded 8 at a time: their shading inputs, their indices in the
// reduced grid and their vignetting.
struct SceneRenderer::Impl::CameraPass::BoxQueue {
  SmallLanes lanes;
  int n = 0;
  std::size_t k[8];
  float vig[8];
};

void SceneRenderer::Impl::CameraPass::ReducedBackground() {
  const int rw = im_.reduced_w, rh = im_.reduced_h;
  sc_->reduced_bgr.resize(3 * static_cast<std::size_t>(rw) * rh + 1);  // + 1: PoolRow's 4-wide stores
  sc_->reduced_id.resize(static_cast<std::size_t>(rw) * rh);
  const auto& soa = im_.reduced_ray_soa[cam_];
  BoxQueue queue;
  for (int i = 0; i < rh; ++i) {
    const std::size_t k0 = static_cast<std::size_t>(i) * rw;
    im_.PoolRow(f_, &soa[0][k0], &soa[1][k0], &soa[2][k0], &soa[3][k0], rw, sc_, &sc_->reduced_bgr[3 * k0]);
    std::fill(&sc_->reduced_id[k0], &sc_->reduced_id[k0] + rw, std::uint8_t{kIdPool});
    ReducedBoxes(i, &queue);
  }
  ShadeQueuedBoxes(&queue);
}

void SceneRenderer::Impl::CameraPass::ReducedBoxes(int i, BoxQueue* q) {
  // Samples in tiles with boxes: the block and plate in front of the pool.
  const std::size_t k0 = static_cast<std::size_t>(i) * im_.reduced_w;
  const RayEntry* reduced_rays = im_.reduced_rays[cam_].data();
  const int ys = std::min(height_ - 1, im_.background_scale * i + (im_.background_scale - 1) / 2);
  const std::uint8_t* tile_boxes = &f_.tile_big[static_cast<std::size_t>(ys / kTile) * im_.tiles_x];
  for (int tx = 0; tx < im_.tiles_x; ++tx) {
    const unsigned bits = tile_boxes[tx];
    if (!bits) continue;
    for (int j = im_.tile_j0[tx]; j < im_.tile_j0[tx + 1]; ++j) {
      const std::size_t k = k0 + j;
      const RayEntry& r = reduced_rays[k];
      BoxHit bh;
      im_.TraceBoxes(f_, r.d, bits, &bh);
      if (!(bh.t < kNoHit)) continue;
      sc_->reduced_id[k] = bh.id;
      if (use_avx2_ && !bh.in_hole && !im_.shadows_on) {
        SmallLanes& l = q->lanes;
        const int n = q->n;
        l.dx[n] = r.d.x, l.dy[n] = r.d.y, l.dz[n] = r.d.z, l.t[n] = bh.t;
        l.nx[n] = bh.n_C.x, l.ny[n] = bh.n_C.y, l.nz[n] = bh.n_C.z;
        l.ab[n] = bh.albedo.x, l.ag[n] = bh.albedo.y, l.ar[n] = bh.albedo.z;
        l.spec[n] = 0.f;
        q->k[n] = k;
        q->vig[n] = r.vig;
        if (++q->n == 8) ShadeQueuedBoxes(q);
        continue;
      }
      V3 c = im_.ShadeBox(f_, r.d, bh) * r.vig;
      float* p = &sc_->reduced_bgr[3 * k];
      p[0] = std::min(c.x, 255.f);
      p[1] = std::min(c.y, 255.f);
      p[2] = std::min(c.z, 255.f);
    }
  }
}

void SceneRenderer::Impl::CameraPass::ShadeQueuedBoxes(BoxQueue* q) {
#if defined(__x86_64__) && defined(__GNUC__)
  if (q->n == 0) return;
  for (int i = q->n; i < 8; ++i) q->lanes.CopyShadeInputs(i, 0);
  internal::ShadeAvx2(shade_k_, &q->lanes);
  for (int i = 0; i < q->n; ++i) {
    const V3 c = V3(q->lanes.cb[i], q->lanes.cg[i], q->lanes.cr[i]) * q->vig[i];
    float* p = &sc_->reduced_bgr[3 * q->k[i]];
    p[0] = std::min(c.x, 255.f);
    p[1] = std::min(c.y, 255.f);
    p[2] = std::min(c.z, 255.f);
  }
  q->n = 0;
#else
  (void)q;
#endif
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

}  // namespace stereodock::render
