// The 3D-model-to-2D fitness (paper §4.2.3, Fig. 7; docs/fitness.md §2): for a candidate pose, each
// sphere's exact silhouette (an ellipse) is projected into both cameras; a fixed pattern of
// points is read from that sphere's colour mask in the inner area (the silhouette) and in
// the outer ring around it;
//   f_ci = inner_matches / inner_points - w_out * outer_matches / outer_points,
//   F_c  = mean_i f_ci,   F = (F_left + F_right) / 2.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "stereodock/estimation/sample_pattern.h"
#include "stereodock/geometry/stereo_rig.h"
#include "stereodock/marker/marker_model.h"
#include "stereodock/vision/hue_masks.h"

namespace stereodock::estimation {

struct FitnessOptions {
  int inner_points = 64;      ///< sample points in each sphere's silhouette
  int outer_points = 64;      ///< sample points in each sphere's outer ring
  double outer_scale = 1.5;   ///< outer radius of the ring / silhouette radius
  double outer_weight = 1.0;  ///< w_out

  bool IsValid(std::string* why) const;
};

/// Per-camera, per-sphere terms of one evaluation (for tests, reports and debugging).
struct FitnessDetail {
  static constexpr int kMax = marker::MarkerModel::kMaxSpheres;
  std::array<std::array<double, kMax>, 2> inner_fraction{};  ///< [camera][sphere]
  std::array<std::array<double, kMax>, 2> outer_fraction{};
  std::array<std::array<double, kMax>, 2> f{};
  std::array<double, 2> camera_fitness{};  ///< F_left, F_right
  double fitness = 0.0;                    ///< F
};

/// The fitness function bound to one rig and marker. Thread-safe (const) once built.
/// Bound to a rig with lens distortion it is exact but slow (every sample point through the
/// lens model, internal::CountMatchesReference); PoseEstimator therefore binds it to the
/// ideal rig of estimation/ideal_view.h and scores the remapped codes (docs/fitness.md §2a).
class FitnessFunction {
 public:
  FitnessFunction(const geometry::StereoRig& rig, const marker::MarkerModel& marker,
                  const FitnessOptions& options);

  /// F for the pose H_T_M on one frame's colour codes (both CV_8UC1 at the rig's size).
  double Evaluate(const vision::StereoCodes& codes, const geometry::Isometry3& H_T_M) const;
  /// f of sphere `index` alone at centre `center_H` (m, in H), averaged over both
  /// cameras: the per-sphere term of F used by the refinement's local search.
  double SphereFitness(const vision::StereoCodes& codes, int index,
                       const geometry::Vec3& center_H) const;
  /// F with all its terms.
  FitnessDetail EvaluateDetail(const vision::StereoCodes& codes,
                               const geometry::Isometry3& H_T_M) const;

  const SamplePattern& pattern() const { return pattern_; }
  const FitnessOptions& options() const { return options_; }
  const geometry::StereoRig& rig() const { return rig_; }
  const marker::MarkerModel& marker() const { return marker_; }

 private:
  /// Inner and outer match counts of sphere `i` in camera `c` (the fast path; distorted
  /// cameras and degenerate silhouettes fall back to internal::CountMatchesReference).
  void CountMatches(const cv::Mat& code, int c, int i, const geometry::Vec3& center_C,
                    int* inner, int* outer) const;

  geometry::StereoRig rig_;
  marker::MarkerModel marker_;
  FitnessOptions options_;
  SamplePattern pattern_;
  /// pattern_ copied with each section zero-padded to a multiple of 8 points (SIMD width);
  /// padding points are computed but never counted.
  std::vector<float> inner_u_, inner_v_, outer_u_, outer_v_;
  /// Largest |(u, v)| of any pattern point (slightly inflated): bounds the pattern's
  /// pixel footprint for the all-inside / all-outside tests.
  double pattern_radius_ = 0.0;
};

namespace internal {

/// The slow, obvious fitness of docs/fitness.md §2, kept as the reference of the fast path (tests and
/// benchmarks only): every step in double through the generic geometry API
/// (SphereSilhouette, PinholeCamera::NormalizedToPixel, InImage), one point at a time.
double EvaluateReference(const FitnessFunction& fitness, const vision::StereoCodes& codes,
                         const geometry::Isometry3& H_T_M);
/// Reference inner and outer match counts of sphere `index` at `center_C` (camera `side`).
void CountMatchesReference(const FitnessFunction& fitness, const cv::Mat& code,
                           geometry::Side side, int index, const geometry::Vec3& center_C,
                           int* inner, int* outer);

}  // namespace internal
}  // namespace stereodock::estimation
