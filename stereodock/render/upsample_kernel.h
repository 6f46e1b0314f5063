// The row kernels of the renderer's upsampling stage (render/upsample.cc, docs/simd.md):
// a reduced row widened 4 × in floats, and the vertical interpolation of two widened rows
// with the sensor's noise into 8-bit pixels. Each is one Highway kernel beside its plain C++
// reference (`...Scalar`), the same bytes on every target of common/simd.h
// (tests/common/simd_equivalence_test.cc). Raw rows, no OpenCV, so that they build for the
// aarch64 harness (scripts/cross-aarch64.sh).
#pragma once

#include <cstdint>

namespace stereodock::render::internal {

/// The 4 × widening of a reduced BGR row (background_scale 4) between its samples:
/// interval j (samples j and j + 1, 3 floats each at src + 3 j) gives the 4 pixels that lie
/// between them, with weights 7/8, 5/8, 3/8, 1/8 on sample j:
///   dst[12 j + 3 k + c] = sat16(round((src[3 j + c] (7 - 2 k) / 2) + (src[3 j + 3 + c] (1 + 2 k) / 2)))
/// (DN × 4; two float products and their float sum, rounded to the nearest integer with ties
/// to even, saturated to int16), for j < intervals, k < 4, c < 3. Reads src[0, 3 intervals
/// + 3), writes dst[0, 12 intervals). |src| < 2^20 (the renderer's DN are at most 255).
void WidenIntervalsX4(const float* src, int intervals, std::int16_t* dst);
void WidenIntervalsX4Scalar(const float* src, int intervals, std::int16_t* dst);

/// One output row of the vertical interpolation, in DN × 4 with weights in 1/16:
///   dst[k] = clamp((h0[k] w0 + h1[k] w1 + 64 nz[k] + 32) >> 6, 0, 255),  k < n.
/// The vector targets compute it in 16-bit lanes: inputs must keep the sum within int16
/// (|h0 w0 + h1 w1 + 64 nz + 32| < 2^15; the renderer's h <= 1020 and w0 + w1 = 16 do).
void VerticalRow(const std::int16_t* h0, const std::int16_t* h1, std::int16_t w0, std::int16_t w1,
                 const std::int8_t* nz, std::uint8_t* dst, int n);
void VerticalRowScalar(const std::int16_t* h0, const std::int16_t* h1, std::int16_t w0, std::int16_t w1,
                       const std::int8_t* nz, std::uint8_t* dst, int n);

}  // namespace stereodock::render::internal
