// One camera's image of one frame, stage by stage (internal). SceneRenderer::Impl::
// RenderCamera runs the stages in this order, each in its file (docs/rendering.md "Code
// layout"):
//   1. ReducedBackground      background_pass.cc  pool, block and plate every background_scale px
//   2. MarkDisagreeingCells   edges.cc            cells whose samples saw different objects
//   3. InterpolateToFullSize  upsample.cc         bilinear to full size, sensor noise fused in
//   4. MarkPixelsToCast       full_res_pass.cc    small objects' rectangles, disagreeing cells
//   5. CastMarkedPixels       full_res_pass.cc    small objects (small_objects.cc) over the
//                                                 background (edges.cc in disagreeing cells)
//   6. AntialiasEdges         edges.cc            edges between background objects
//   7. DrawBubbles            bubbles.cc          bubbles over everything
#pragma once

#include <algorithm>
#include <cstdint>

#include <opencv2/core.hpp>

#include "stereodock/render/scene_impl.h"
#include "stereodock/render/scene_lanes.h"

namespace stereodock::render {

namespace internal {

// Marks of a full-resolution pixel (Scratch::marks).
enum : std::uint8_t {
  kNeedSmall = 1,  // in a small object's rectangle
  kNeedFull = 2,   // in a disagreeing cell: trace the background too
  kNeedEdge = 4,   // on an edge between background objects
  kHasSmall = 8,   // a small object contributes to the pixel
};

// The box of a background object id: bit 0 the block (ids 1..7), bit 1 the plate (8..13), 0
// the pool.
inline unsigned BoxBitOf(std::uint8_t id) { return id == kIdPool ? 0u : (id >= kIdPlate ? 2u : 1u); }

// v rounded to the nearest integer and saturated to 0..255.
inline std::uint8_t Sat8(float v) {
  const int i = static_cast<int>(v + 0.5f);
  return static_cast<std::uint8_t>(std::clamp(i, 0, 255));
}

}  // namespace internal

class SceneRenderer::Impl::CameraPass {
 public:
  CameraPass(const Impl& scene, int cam, const CameraFrame& f, const FrameEffects& fe, Scratch* sc,
             cv::Mat* out);

  // 1. The reduced background pass: the pool along every reduced ray (PoolRow), the block and
  // the plate in front of it in the tiles they may cover.
  void ReducedBackground();
  // 2. Cells of the reduced grid whose four samples saw different objects (Scratch::cell_differs).
  void MarkDisagreeingCells();
  // 3. The reduced image interpolated to full size, horizontally in floats, vertically in
  // integers with the sensor noise added, into the output image.
  void InterpolateToFullSize();
  // 4. Which pixels to ray-cast (Scratch::marks): the parts of the small objects' rectangles
  // in culling blocks whose rays may reach them, and the pixels of disagreeing cells.
  void MarkPixelsToCast();
  // 5. Ray-casting the marked pixels; returns how many.
  long CastMarkedPixels();
  // 6. Antialiasing the edges between background objects; returns how many edge pixels.
  long AntialiasEdges();
  // The marks cleared for the next frame (only where set).
  void ClearMarks();
  // 7. The bubbles, over everything; returns how many pixels they cover.
  long DrawBubbles();

 private:
  struct BoxQueue;  // background_pass.cc
  // A small object along a pixel's ray: its index, depth, coverage of the pixel, the distance
  // it is shaded at and (cylinders) the position along the axis, and whether the ray hits it.
  struct SmallSample {
    int k;
    float depth, cov, t, s;
    bool hit;
  };

  // 1 (background_pass.cc): the box samples of reduced row i; box samples shaded 8 at a time.
  void ReducedBoxes(int i, BoxQueue* q);
  void ShadeQueuedBoxes(BoxQueue* q);
  // 3 (upsample.cc): one reduced row interpolated to full width (DN × 4).
  void WidenRow(const float* src, std::int16_t* dst) const;
  // 4 (full_res_pass.cc)
  void MarkRect(int x0, int y0, int x1, int y1, std::uint8_t bit);
  void FindBlockSmall();
  // 5, small objects (small_objects.cc): the objects of `mask` along d with their coverage
  // (<= 8), one of them shaded, one pixel cast, and 8 pixels of a row cast with AVX2.
  inline int SmallQuery(const V3& d, std::uint64_t mask, SmallSample* found) const;
  inline V3 ShadeSmallSample(const V3& d, const SmallSample& q) const;
  void Cast(int x, int y, bool full, std::uint64_t mask);
  void CastSmallLanes(int x0, int y, internal::SmallLanes* sl);
  // 5, the background at full resolution (edges.cc): the boxes a disagreeing cell's samples
  // saw, the colour of a background object from the samples that saw it, the background
  // along a pixel's ray, and 8 background pixels of a row with their boxes traced together
  // (the kernel TraceBoxLanes, on every SIMD target).
  inline unsigned CellBoxBits(int x, int y) const;
  inline V3 SameIdColour(const BoxHit& bh, const V3& d, float vig, int x, int y) const;
  inline V3 Background(const V3& d, float vig, int x, int y, bool full, std::uint8_t* id_out, float* t_out,
                       unsigned may_occlude = 3u) const;
  void CastBoxLanes(int x0, int y, internal::BoxLanes* bl);
  // 6 (edges.cc)
  void MarkEdgePixels();
  long SupersampleEdges();
  long BlendEdges();
  // 7 (bubbles.cc)
  long DrawBubble(const Bubble& b);

  // The reduced pass's object id at sample (i, j), clamped to the grid.
  std::uint8_t ReducedIdAt(int i, int j) const {
    return sc_->reduced_id[static_cast<std::size_t>(std::clamp(i, 0, im_.reduced_h - 1)) * im_.reduced_w +
                           std::clamp(j, 0, im_.reduced_w - 1)];
  }
  // ... at the sample to the upper left of pixel (x, y).
  std::uint8_t ReducedIdOfPixel(int x, int y) const { return ReducedIdAt(im_.sample_row[y], im_.sample_col[x]); }
  // Row y of this frame's noise (3 values a pixel), null without noise.
  const std::int8_t* NoiseRow(int y) const { return sc_->noise_rows[y]; }
  // Pixel (x, y) of the output: colour c (DN) plus its noise, saturated to 8 bit.
  void Write(int x, int y, const V3& c) {
    std::uint8_t* p = out_->ptr<std::uint8_t>(y) + 3 * x;
    const std::int8_t* nz = noisy_ ? NoiseRow(y) + 3 * x : nullptr;
    p[0] = internal::Sat8(c.x + (nz ? nz[0] : 0));
    p[1] = internal::Sat8(c.y + (nz ? nz[1] : 0));
    p[2] = internal::Sat8(c.z + (nz ? nz[2] : 0));
  }
  // The rays of pixels x0 .. x0 + 7 of row y into lane arrays; lanes past the row's end get
  // its last ray (unused).
  void LaneRays(int x0, int y, float* dx, float* dy, float* dz) const {
    const RayEntry* row = rays_ + static_cast<std::size_t>(y) * width_;
    for (int i = 0; i < 8; ++i) {
      const RayEntry& re = row[std::min(x0 + i, width_ - 1)];
      dx[i] = re.d.x, dy[i] = re.d.y, dz[i] = re.d.z;
    }
  }

  const Impl& im_;
  const int cam_;
  const CameraFrame& f_;
  const FrameEffects& fe_;
  Scratch* const sc_;
  cv::Mat* const out_;
  const int width_, height_;
  const bool use_avx2_;         // the AVX2 kernels (the CPU has AVX2, ForceSse2 is off)
  const bool noisy_;            // the sensor adds noise
  const RayEntry* const rays_;  // this camera's pixel rays
  const float focal_px_;        // fx: a pixel is 1/fx rad (coverage of cylinders, bubbles)
#if defined(__x86_64__) && defined(__GNUC__)
  const internal::ShadeConsts shade_k_;
  const internal::BoxConsts box_k_;
#endif
  V3 face_n_[6];  // the boxes' face normals in C
};

// The per-pixel helpers that more than one stage file calls, defined here so that they inline
// (as the other per-pixel helpers do within their files: `inline` members, each defined in
// the one file that calls it).

inline unsigned SceneRenderer::Impl::CameraPass::CellBoxBits(int x, int y) const {
  // The boxes that the samples of pixel (x, y)'s cell saw (ids 1..7 block, 8..13 plate).
  const std::size_t xw = static_cast<std::size_t>(im_.reduced_w) + 2;
  const std::uint8_t* e0 =
      &sc_->reduced_id_ext[static_cast<std::size_t>(im_.sample_row[y] + 1) * xw + (im_.sample_col[x] + 1)];
  unsigned bits = 0;
  for (const std::uint8_t id : {e0[0], e0[1], e0[xw], e0[xw + 1]}) bits |= internal::BoxBitOf(id);
  return bits;
}

inline V3 SceneRenderer::Impl::CameraPass::SameIdColour(const BoxHit& bh, const V3& d, float vig, int x, int y) const {
  // Colour of the background object `bh` (or the pool) at pixel (x, y): the reduced samples
  // that saw the same object, interpolated; shaded afresh when none did.
  const int rw = im_.reduced_w, rh = im_.reduced_h;
  const std::uint8_t id = bh.t < internal::kNoHit ? bh.id : std::uint8_t{internal::kIdPool};
  const float u = float(x), v = float(y);
  const float su = std::clamp((u + 0.5f) / im_.background_scale - 0.5f, 0.f, static_cast<float>(rw - 1));
  const float sv = std::clamp((v + 0.5f) / im_.background_scale - 0.5f, 0.f, static_cast<float>(rh - 1));
  const int j0 = std::min(static_cast<int>(su), std::max(0, rw - 2)), j1 = std::min(j0 + 1, rw - 1);
  const int i0 = std::min(static_cast<int>(sv), std::max(0, rh - 2)), i1 = std::min(i0 + 1, rh - 1);
  const float a = su - j0, b = sv - i0;
  const int ii[4] = {i0, i0, i1, i1}, jj[4] = {j0, j1, j0, j1};
  const float ww[4] = {(1 - a) * (1 - b), a * (1 - b), (1 - a) * b, a * b};
  V3 acc(0, 0, 0);
  float wsum = 0.f;
  for (int q = 0; q < 4; ++q) {
    const std::size_t k = static_cast<std::size_t>(ii[q]) * rw + jj[q];
    if (sc_->reduced_id[k] != id) continue;
    const float* p = &sc_->reduced_bgr[3 * k];
    acc += V3(p[0], p[1], p[2]) * (ww[q] + 1e-4f);
    wsum += ww[q] + 1e-4f;
  }
  if (wsum > 0.f) return acc * (1.0f / wsum);
  return (bh.t < internal::kNoHit ? im_.ShadeBox(f_, d, bh) : im_.TracePool(f_, d)) * vig;
}

}  // namespace stereodock::render
