// Stage 3 of a camera's image (docs/rendering.md "Code layout"): the reduced background
// interpolated to full size, as bilinear resizing would (x_src = (x + 0.5)/s - 0.5), with the
// sensor's noise added and the result saturated to 8 bit. Horizontally in floats at the
// reduced rows (DN × 4 in int16; for background_scale 4 between the row's first and last
// samples the kernel WidenIntervalsX4, elsewhere the plain bilinear formula), vertically in
// integers: (h0·w0 + h1·w1 + 64·noise + 32) / 64 (the kernel VerticalRow). The kernels are
// render/upsample_kernel.{h,cc} (Highway, every SIMD target the same bytes; docs/simd.md).
#include <algorithm>

#include "stereodock/render/camera_pass.h"
#include "stereodock/render/upsample_kernel.h"

namespace stereodock::render {

void SceneRenderer::Impl::CameraPass::InterpolateToFullSize() {
  const int row_bytes = 3 * width_;
  sc_->wide_rows.resize(static_cast<std::size_t>(im_.reduced_h) * row_bytes);
  for (int i = 0; i < im_.reduced_h; ++i)
    WidenRow(&sc_->reduced_bgr[3 * static_cast<std::size_t>(i) * im_.reduced_w],
             &sc_->wide_rows[static_cast<std::size_t>(i) * row_bytes]);
  out_->create(height_, width_, CV_8UC3);
  static const std::int8_t kZeros[4096 * 3] = {};
  for (int y = 0; y < height_; ++y) {
    const std::int16_t* h0 = &sc_->wide_rows[static_cast<std::size_t>(im_.vinterp_row0[y]) * row_bytes];
    const std::int16_t* h1 = &sc_->wide_rows[static_cast<std::size_t>(im_.vinterp_row1[y]) * row_bytes];
    const std::int16_t w1 = im_.vinterp_w1[y], w0 = static_cast<std::int16_t>(16 - w1);
    const std::int8_t* nz = noisy_ ? NoiseRow(y) : kZeros;
    std::uint8_t* dst = out_->ptr<std::uint8_t>(y);
    internal::VerticalRow(h0, h1, w0, w1, nz, dst, row_bytes);
  }
}

void SceneRenderer::Impl::CameraPass::WidenRow(const float* src, std::int16_t* dst) const {
  int x = 0;
  if (im_.background_scale == 4) {
    // Pixels 4j+2 .. 4j+5 lie between samples j and j+1 (weights 7/8, 5/8, 3/8, 1/8). The
    // first two pixels copy sample 0; the kernel takes an even number of intervals up to
    // j = reduced_w - 3 (as the SSE2 code it replaced did, so the images stay the same), the
    // formula below the rest.
    for (; x < 2; ++x)
      for (int c = 0; c < 3; ++c) dst[3 * x + c] = static_cast<std::int16_t>(4.0f * src[c] + 0.5f);
    const int intervals = im_.reduced_w >= 4 ? (im_.reduced_w - 2) / 2 * 2 : 0;
    internal::WidenIntervalsX4(src, intervals, dst + 3 * 2);
    x = 4 * intervals + 2;
  }
  // The plain bilinear formula (the rest of the row, or all of it).
  for (; x < width_; ++x) {
    const float* a = src + im_.hinterp_off0[x];
    const float* b = src + im_.hinterp_off1[x];
    const float t = im_.hinterp_w1[x] * (1.0f / 256.0f);
    for (int c = 0; c < 3; ++c) dst[3 * x + c] = static_cast<std::int16_t>(4.0f * (a[c] + (b[c] - a[c]) * t) + 0.5f);
  }
}

}  // namespace stereodock::render
