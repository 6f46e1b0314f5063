// Edges between background objects (pool, block faces, hole, plate), stages 2, 5 and 6 of a
// camera's image (docs/rendering.md "Code layout"): the reduced cells whose four samples saw
// different objects; at full resolution in such cells, the background along a pixel's ray,
// coloured from the reduced samples that saw the same object (crisp edges, no bleeding), its
// boxes traced one ray at a time (TraceBoxes) or 8 at a time (CastBoxLanes, the kernel
// TraceBoxLanes of render/box_kernel.h); and the antialiasing of the edge pixels, supersampled or blended with their
// neighbours across the edge.
#include <algorithm>

#include "stereodock/render/camera_pass.h"

namespace stereodock::render {

using internal::BoxLanes;
using internal::kHasSmall;
using internal::kIdBlock;
using internal::kIdPlate;
using internal::kIdPool;
using internal::kNeedEdge;
using internal::kNeedFull;
using internal::kNoHit;
using internal::kTile;
using internal::Normalized;

void SceneRenderer::Impl::CameraPass::MarkDisagreeingCells() {
  const int rw = im_.reduced_w, rh = im_.reduced_h;
  const int ew = rw + 1, eh = rh + 1;
  sc_->cell_differs.assign(static_cast<std::size_t>(ew) * eh, 0);
  // Extended id grid (replicated border): extended cell (ci, cj) spans ids (ci..ci+1, cj..cj+1).
  const int xw = rw + 2;
  sc_->reduced_id_ext.resize(static_cast<std::size_t>(xw) * (rh + 2));
  for (int i = -1; i <= rh; ++i) {
    std::uint8_t* row = &sc_->reduced_id_ext[static_cast<std::size_t>(i + 1) * xw];
    const std::uint8_t* src = &sc_->reduced_id[static_cast<std::size_t>(std::clamp(i, 0, rh - 1)) * rw];
    row[0] = src[0];
    std::copy(src, src + rw, row + 1);
    row[rw + 1] = src[rw - 1];
  }
  for (int ci = 0; ci < eh; ++ci) {
    const std::uint8_t* r0 = &sc_->reduced_id_ext[static_cast<std::size_t>(ci) * xw];
    const std::uint8_t* r1 = r0 + xw;
    std::uint8_t* cell = &sc_->cell_differs[static_cast<std::size_t>(ci) * ew];
    for (int cj = 0; cj < ew; ++cj) {
      const std::uint8_t a = r0[cj];
      cell[cj] = static_cast<std::uint8_t>((r0[cj + 1] != a) | (r1[cj] != a) | (r1[cj + 1] != a));
    }
  }
}

void SceneRenderer::Impl::CameraPass::CastBoxLanes(int x0, int y, BoxLanes* bl) {
  // Cast of full-resolution background pixels that no small object reaches (lanes of `bl`
  // with bits >= 0), their boxes traced 8 at a time; rays into the hole go through Cast.
  const RayEntry* row = rays_ + static_cast<std::size_t>(y) * width_;
  LaneRays(x0, y, bl->dx, bl->dy, bl->dz);
  internal::TraceBoxLanes(box_k_, bl);
  std::uint8_t* ids = &sc_->pixel_id[static_cast<std::size_t>(y) * width_];
  for (int i = 0; i < 8; ++i) {
    if (bl->bits[i] < 0) continue;
    const int x = x0 + i;
    if (bl->hole[i]) {
      Cast(x, y, true, 0);
      continue;
    }
    BoxHit bh;
    if (bl->which[i]) {
      const bool is_block = bl->which[i] == 1;
      bh.t = bl->t[i];
      bh.n_C = face_n_[bl->face[i]];
      bh.albedo = is_block ? im_.block.albedo : im_.plate.albedo;
      bh.id = static_cast<std::uint8_t>((is_block ? kIdBlock : kIdPlate) + bl->face[i]);
      bh.ao = 1.f;
      bh.in_hole = false;
    }
    const RayEntry& re = row[x];
    Write(x, y, SameIdColour(bh, re.d, re.vig, x, y));
    ids[x] = bh.t < kNoHit ? bh.id : std::uint8_t{kIdPool};
  }
}

long SceneRenderer::Impl::CameraPass::AntialiasEdges() {
  // The edges between background objects (box faces, hole, pool) in the disagreeing cells:
  // supersampled, or (supersample = 1) blended with the neighbours across the edge. Small
  // objects' edges are already antialiased analytically.
  MarkEdgePixels();
  sc_->edge_pixels.clear();
  return im_.options.supersample > 1 ? SupersampleEdges() : BlendEdges();
}

void SceneRenderer::Impl::CameraPass::MarkEdgePixels() {
  // Both pixels of a differing pair in disagreeing cells; pixels with a small object keep
  // their (already antialiased) colour.
  auto is_edge = [&](std::size_t i, std::size_t j) {
    return (sc_->marks[i] & kNeedFull) && (sc_->marks[j] & kNeedFull) && sc_->pixel_id[i] != sc_->pixel_id[j];
  };
  auto mark_edge = [&](std::size_t i) {
    if (!(sc_->marks[i] & kHasSmall)) sc_->marks[i] |= kNeedEdge;
  };
  for (const std::int32_t px : sc_->full_pixels) {
    const int y = px / width_, x = px - y * width_;
    const std::size_t i = static_cast<std::size_t>(px);
    if (x + 1 < width_ && is_edge(i, i + 1)) {
      mark_edge(i);
      mark_edge(i + 1);
    }
    if (y + 1 < height_ && is_edge(i, i + width_)) {
      mark_edge(i);
      mark_edge(i + width_);
    }
  }
}

long SceneRenderer::Impl::CameraPass::SupersampleEdges() {
  const int ss = im_.options.supersample;
  const float inv_n = 1.0f / (ss * ss);
  long edges = 0;
  for (std::size_t e = 0; e < sc_->full_pixels.size(); ++e) {
    const int y = sc_->full_pixels[e] / width_, x = sc_->full_pixels[e] - y * width_;
    if (!(sc_->marks[sc_->full_pixels[e]] & kNeedEdge)) continue;
    ++edges;
    const float vig = rays_[static_cast<std::size_t>(y) * width_ + x].vig;
    const std::size_t tile = static_cast<std::size_t>(y / kTile) * im_.tiles_x + x / kTile;
    // Which object each sub-ray sees; each distinct one coloured once.
    struct Slot {
      BoxHit bh;
      V3 d;
      int count;
    } slots[4];
    int nslots = 0;
    for (int sy = 0; sy < ss; ++sy) {
      for (int sx = 0; sx < ss; ++sx) {
        const RayEntry re = im_.RayAt(cam_, x - 0.5f + (sx + 0.5f) / ss, y - 0.5f + (sy + 0.5f) / ss);
        BoxHit bh;
        if (f_.tile_big[tile]) im_.TraceBoxes(f_, re.d, f_.tile_big[tile], &bh);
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
    for (int i = 0; i < nslots; ++i) c += SameIdColour(slots[i].bh, slots[i].d, vig, x, y) * float(slots[i].count);
    Write(x, y, c * inv_n);
  }
  return edges;
}

long SceneRenderer::Impl::CameraPass::BlendEdges() {
  for (const std::int32_t px : sc_->full_pixels)
    if (sc_->marks[px] & kNeedEdge) sc_->edge_pixels.emplace_back(px % width_, px / width_);
  // 70 % own colour, 30 % the mean of the 4-neighbours with another id.
  sc_->edge_colours.resize(sc_->edge_pixels.size());
  for (std::size_t e = 0; e < sc_->edge_pixels.size(); ++e) {
    const int x = sc_->edge_pixels[e].first, y = sc_->edge_pixels[e].second;
    const std::size_t i = static_cast<std::size_t>(y) * width_ + x;
    const cv::Vec3b own = out_->at<cv::Vec3b>(y, x);
    int acc[3] = {0, 0, 0}, cnt = 0;
    const int dx[4] = {-1, 1, 0, 0}, dy[4] = {0, 0, -1, 1};
    for (int q = 0; q < 4; ++q) {
      const int xn = x + dx[q], yn = y + dy[q];
      if (xn < 0 || yn < 0 || xn >= width_ || yn >= height_) continue;
      const std::size_t j = static_cast<std::size_t>(yn) * width_ + xn;
      if (!(sc_->marks[j] & kNeedFull) || sc_->pixel_id[j] == sc_->pixel_id[i]) continue;
      const cv::Vec3b& v = out_->at<cv::Vec3b>(yn, xn);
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
    sc_->edge_colours[e] = blended;
  }
  for (std::size_t e = 0; e < sc_->edge_pixels.size(); ++e)
    out_->at<cv::Vec3b>(sc_->edge_pixels[e].second, sc_->edge_pixels[e].first) = sc_->edge_colours[e];
  return static_cast<long>(sc_->edge_pixels.size());
}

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

}  // namespace stereodock::render
