// Stages 4 and 5 of a camera's image (docs/rendering.md "Code layout"): which pixels to ray-cast at
// full resolution (the parts of the small objects' rectangles in culling blocks whose rays may
// reach them, and every pixel of a disagreeing cell), and the sweep over them, row by row in
// groups of 8: background pixels of disagreeing cells with their boxes traced 8 at a time
// (CastBoxLanes, edges.cc), small objects over the interpolated background 8 at a time
// (CastSmallLanes, small_objects.cc), every other marked pixel one by one (Cast).
#include <algorithm>
#include <cstring>

#include "stereodock/render/camera_pass.h"

namespace stereodock::render {

using internal::BoxLanes;
using internal::Cylinder;
using internal::Dot;
using internal::kBlock;
using internal::kNeedFull;
using internal::kNeedSmall;
using internal::kTile;
using internal::SmallLanes;
using internal::SmallObject;

namespace {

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

}  // namespace

void SceneRenderer::Impl::CameraPass::MarkPixelsToCast() {
  const std::size_t npx = static_cast<std::size_t>(width_) * height_;
  if (sc_->marks.size() != npx) sc_->marks.assign(npx, 0);
  sc_->pixel_id.resize(npx);
  sc_->marks_x0.assign(height_, width_);
  sc_->marks_x1.assign(height_, 0);
  FindBlockSmall();
  // The small objects' rectangles, in runs of culling blocks that may see the object.
  for (const auto& kr : f_.small_rects) {
    const cv::Rect& r = kr.second;
    const std::uint64_t bit = std::uint64_t{1} << kr.first;
    const int rx1 = r.x + r.width, ry1 = r.y + r.height;
    for (int by = r.y / kBlock; by <= (ry1 - 1) / kBlock; ++by) {
      const std::uint64_t* bm = &sc_->block_small[static_cast<std::size_t>(by) * im_.blocks_x];
      const int y0 = std::max(r.y, by * kBlock), y1 = std::min(ry1, (by + 1) * kBlock);
      for (int bx = r.x / kBlock; bx <= (rx1 - 1) / kBlock; ++bx) {
        if (!(bm[bx] & bit)) continue;
        int bx1 = bx + 1;  // a run of blocks that may see the object
        while (bx1 <= (rx1 - 1) / kBlock && (bm[bx1] & bit)) ++bx1;
        MarkRect(std::max(r.x, bx * kBlock), y0, std::min(rx1, bx1 * kBlock), y1, kNeedSmall);
        bx = bx1;
      }
    }
  }
  // The disagreeing cells.
  const int ew = im_.reduced_w + 1, eh = im_.reduced_h + 1;
  for (int ci = 0; ci < eh; ++ci)
    for (int cj = 0; cj < ew; ++cj)
      if (sc_->cell_differs[static_cast<std::size_t>(ci) * ew + cj] && im_.cell_px0[cj] < im_.cell_px1[cj] &&
          im_.cell_py0[ci] < im_.cell_py1[ci])
        MarkRect(im_.cell_px0[cj], im_.cell_py0[ci], im_.cell_px1[cj], im_.cell_py1[ci], kNeedFull);
}

void SceneRenderer::Impl::CameraPass::MarkRect(int x0, int y0, int x1, int y1, std::uint8_t bit) {
  for (int y = y0; y < y1; ++y) {
    std::uint8_t* n = &sc_->marks[static_cast<std::size_t>(y) * width_];
    for (int x = x0; x < x1; ++x) n[x] |= bit;
    sc_->marks_x0[y] = std::min(sc_->marks_x0[y], x0);
    sc_->marks_x1[y] = std::max(sc_->marks_x1[y], x1);
  }
}

void SceneRenderer::Impl::CameraPass::FindBlockSmall() {
  // Culling blocks: the small objects of a tile that may reach each of its blocks' rays;
  // only the parts of the objects' rectangles in such blocks are ray-cast.
  const int blocks_x = im_.blocks_x, blocks_y = im_.blocks_y;
  sc_->block_small.assign(static_cast<std::size_t>(blocks_x) * blocks_y, 0);
  constexpr int bpt = kTile / kBlock;
  const V3* ba = im_.block_axis[cam_].data();
  const float* bs = im_.block_spread[cam_].data();
  for (int ty = 0; ty < im_.tiles_y; ++ty)
    for (int tx = 0; tx < im_.tiles_x; ++tx) {
      const std::uint64_t m = f_.tile_small[static_cast<std::size_t>(ty) * im_.tiles_x + tx];
      if (!m) continue;
      for (int by = ty * bpt; by < std::min(blocks_y, (ty + 1) * bpt); ++by)
        for (int bx = tx * bpt; bx < std::min(blocks_x, (tx + 1) * bpt); ++bx) {
          const std::size_t b = static_cast<std::size_t>(by) * blocks_x + bx;
          std::uint64_t bm = 0;
          for (std::uint64_t mm = m; mm; mm &= mm - 1) {
            const int k = __builtin_ctzll(mm);
            if (BlockMayReach(f_.small[k], ba[b], bs[b])) bm |= std::uint64_t{1} << k;
          }
          sc_->block_small[b] = bm;
        }
    }
}

long SceneRenderer::Impl::CameraPass::CastMarkedPixels() {
  // Background: in agreeing cells the interpolated value; in disagreeing cells the object hit
  // decides which samples to interpolate (shaded afresh when none of them saw it). Small
  // objects: exact hits plus analytic edge coverage, composited over what is behind them.
  // Row by row (full_pixels stays row-major). The background pixels of an 8-pixel group that
  // no small object reaches go through CastBoxLanes together (every SIMD target); with AVX2,
  // those that need only small objects over the interpolated background go through
  // CastSmallLanes together (the same operations as Cast, so the same values); the others,
  // and the lanes it hands back, through Cast.
  BoxLanes full_lanes;
  long detail = 0;
  sc_->full_pixels.clear();
  for (int y = 0; y < height_; ++y) {
    const std::uint8_t* n = &sc_->marks[static_cast<std::size_t>(y) * width_];
    const std::uint64_t* brow = &sc_->block_small[static_cast<std::size_t>(y / kBlock) * im_.blocks_x];
    const std::uint64_t rmask = f_.row_small[y];
    std::uint8_t* ids = &sc_->pixel_id[static_cast<std::size_t>(y) * width_];
    const int x_end = sc_->marks_x1[y];
    for (int x0 = sc_->marks_x0[y] & ~7; x0 < x_end; x0 += 8) {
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
        const std::uint64_t mask = brow[x / kBlock] & rmask & f_.col_small[x];
        if (full) {
          sc_->full_pixels.push_back(y * width_ + x);
          if (mask) {
            Cast(x, y, true, mask);
            continue;
          }
          full_lanes.bits[i] = static_cast<std::int32_t>(CellBoxBits(x, y));
          ++nfull;
        } else if (!mask) {
          ids[x] = ReducedIdOfPixel(x, y);
        } else {
          sl.mask[i] = mask;
          ++nvec;
        }
      }
      if (nfull) {
        for (int i = lanes; i < 8; ++i) full_lanes.bits[i] = -1;
        CastBoxLanes(x0, y, &full_lanes);
      }
      if (!nvec) continue;
      for (int i = lanes; i < 8; ++i) sl.mask[i] = 0;
      if (!use_avx2_ || nvec < 2) {
        for (int i = 0; i < 8; ++i)
          if (sl.mask[i]) Cast(x0 + i, y, false, sl.mask[i]);
        continue;
      }
      CastSmallLanes(x0, y, &sl);
    }
  }
  return detail;
}

void SceneRenderer::Impl::CameraPass::ClearMarks() {
  for (int y = 0; y < height_; ++y)
    if (sc_->marks_x1[y] > sc_->marks_x0[y])
      std::fill(&sc_->marks[static_cast<std::size_t>(y) * width_ + sc_->marks_x0[y]],
                &sc_->marks[static_cast<std::size_t>(y) * width_ + sc_->marks_x1[y]], 0);
}

}  // namespace stereodock::render
