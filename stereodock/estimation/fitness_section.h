// The fitness's inner loop (internal; estimation/fitness.cc uses it): the sum of one sphere's
// mask bytes over one section of the sample pattern, mapped into the code image by an affine
// map. On raw rows so that it builds without OpenCV (scripts/cross-aarch64.sh). Written once
// with Highway beside its scalar reference (common/simd.h, docs/simd.md); every target gives
// the same sum.
#pragma once

#include <cstdint>

namespace stereodock::estimation::internal {

/// Pattern sections are zero-padded to a multiple of this many points (the widest vector:
/// 16 floats with AVX-512).
inline constexpr int kSectionPadding = 16;

/// Affine map of pattern coordinates (u, v) to local pixel coordinates plus 0.5,
///   x_local = ox + (m00 · u + m01 · v),  y_local = oy + (m10 · u + m11 · v)  (float, in this
/// order, no fused multiply-add), whose pixel is (x0 + trunc(x_local), y0 + trunc(y_local)).
/// The caller keeps 0 <= x_local, y_local < 32768 for every pattern point, so truncation is
/// floor.
struct SectionMap {
  float ox, oy, m00, m01, m10, m11;
  int x0, y0;
};

/// An 8-bit code image: rows of `step` bytes, `width` x `height` pixels.
struct CodeRaster {
  const std::uint8_t* data;
  int step, width, height;
};

/// One section of a sample pattern: the points [0, n) of (u, v), padded to a multiple of
/// kSectionPadding.
struct SectionPoints {
  const float* u;
  const float* v;
  int n;
};

/// One sphere in one camera: its map, the camera's code image and the sphere's bit. With
/// `clip`, points whose pixel is off the raster add nothing; without, every pixel must be on
/// it.
struct SectionJob {
  SectionMap map;
  CodeRaster code;
  std::uint32_t mask;
  bool clip;
};

/// For each of `num_jobs` jobs and each of `num_sections` sections, the sum over the section's
/// points of code[pixel] & mask into sums[job · num_sections + section]. One call for all
/// sphere-camera pairs of a candidate, since the fitness makes it once per candidate. On the
/// active SIMD target (simd::ActiveTarget).
void SumSections(const SectionJob* jobs, int num_jobs, const SectionPoints* sections, int num_sections,
                 std::uint32_t* sums);

/// The same in plain C++: the reference every target is compared with.
void SumSectionsScalar(const SectionJob* jobs, int num_jobs, const SectionPoints* sections, int num_sections,
                       std::uint32_t* sums);

}  // namespace stereodock::estimation::internal
