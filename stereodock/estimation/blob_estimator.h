// The classical baseline the paper argues against (Myint et al. §1, §6): 2D features first,
// 3D afterwards. Per sphere, the few largest blobs of its colour in the left image, each
// with its epipolar match in the right, their centres, the perspective bias of a sphere's
// image centre corrected, stereo triangulation; the combination that keeps the marker's
// geometry best, then the least-squares rigid fit (Umeyama) of the model centres. Same per-frame shape as
// PoseEstimator (docs/baseline.md); reports the model fitness (docs/fitness.md §2) at its pose so the
// two are judged by the same F >= 0.5 detection rule.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "stereodock/estimation/fitness.h"
#include "stereodock/estimation/pose_estimator.h"
#include "stereodock/geometry/stereo_rig.h"
#include "stereodock/marker/marker_model.h"
#include "stereodock/vision/hue_masks.h"

namespace stereodock::estimation {

/// How a blob's image centre is measured.
enum class BlobCentre {
  /// Centroid (first moments) of the component with its holes filled (the specular
  /// highlight fails the saturation gate and leaves a hole; filled, it does not pull the
  /// centroid). Exact for a whole silhouette; shifts when part of the sphere is hidden.
  kMoments,
  /// Centre of cv::minEnclosingCircle of the component's outer contour. Unmoved while the
  /// visible rim still spans more than half the outline; less precise on whole blobs
  /// (defined by 2-3 extreme pixels, quantised to the pixel grid).
  kEnclosingCircle,
  /// Moments while the blob fills its enclosing circle as a whole silhouette would (area
  /// ratio >= auto_fill_ratio × the expected b/a), else the enclosing circle: the
  /// precision of moments on whole blobs, the circle's robustness on partly hidden ones.
  kAuto,
};
const char* BlobCentreName(BlobCentre c);

struct BlobEstimatorOptions {
  /// Smallest accepted component, px² (a 40 mm sphere at 1.0 m is ~200 px² on the default
  /// rig; noise speckle and colour fringes are a few px²).
  int min_area_px = 20;
  /// Blobs tried per sphere colour in the left image (the largest first): each with its
  /// epipolar match is triangulated, and the combination whose centres keep the marker's
  /// inter-centre distances best is fitted (a hypothesis-and-verify step; 1: the largest
  /// blob only, as a plain blob detector).
  int candidates_per_colour = 3;
  /// Accept in the right image only components whose centre lies within this distance of
  /// the left centre's epipolar line, px (0: no epipolar gate, the largest blob wins).
  double epipolar_band_px = 8.0;
  BlobCentre centre = BlobCentre::kAuto;
  /// kAuto switches to the enclosing circle below this fraction of the fill a whole
  /// silhouette would have (dimensionless, (0, 1]).
  double auto_fill_ratio = 0.88;
  /// Rounds of the perspective-bias correction (triangulate, predict the silhouette
  /// ellipse's centre offset from the projected sphere centre, subtract); 0 turns it off.
  int bias_iterations = 3;
  /// Largest accepted |measured - model| inter-centre distance, m.
  double distance_tolerance_m = 0.010;
  /// Largest accepted reprojection error of a triangulated centre in either image, px.
  double max_reprojection_px = 3.0;
  /// Smallest accepted depth of a sphere centre in either camera, m (must exceed the
  /// sphere radius for its silhouette to exist).
  double min_depth_m = 0.05;
  /// Largest accepted RMS of the Umeyama fit (model centres vs triangulated), m.
  double max_fit_rms_m = 0.006;
  double detection_threshold = 0.5;  ///< F >= this (and the checks above) means "detected"
  FitnessOptions fitness;            ///< the model fitness (docs/fitness.md §2) reported at the blob pose
  /// The colour masks, as the RM-GA's (EstimatorOptions::mask): adaptive by default, so
  /// that a comparison of the two estimators compares methods, not colour models.
  /// AnyEstimator::Make gives both estimators the RM-GA options' masks.
  vision::MaskOptions mask;

  bool IsValid(std::string* why) const;
};

/// What was measured for one sphere this frame (for tests, debugging and overlays).
struct BlobSphere {
  bool found[2] = {false, false};     ///< a component was accepted in left / right
  int area_px[2] = {0, 0};            ///< its area, px²
  geometry::Vec2 centre_px[2] = {geometry::Vec2::Zero(), geometry::Vec2::Zero()};  ///< raw blob centre
  bool triangulated = false;
  geometry::Vec3 centre_H = geometry::Vec3::Zero();  ///< triangulated (bias-corrected) centre, m
  double reprojection_px = 0.0;       ///< max over both images
};

/// Everything measured in one frame besides the FrameEstimate.
struct BlobDetail {
  std::array<BlobSphere, marker::MarkerModel::kMaxSpheres> spheres{};
  double fit_rms_m = 0.0;          ///< RMS residual of the Umeyama fit, m
  double max_distance_error_m = 0.0;  ///< worst |measured - model| inter-centre distance, m
};

/// Stateless between frames (each frame is measured from scratch); not thread-safe (one
/// estimator per thread: the masker and code images are scratch).
class BlobEstimator {
 public:
  /// Throws std::invalid_argument when options, rig or marker are invalid (the marker needs
  /// at least 3 spheres for a rigid fit).
  BlobEstimator(const geometry::StereoRig& rig, const marker::MarkerModel& marker,
                const BlobEstimatorOptions& options);

  /// Process one stereo frame (BGR, CV_8UC3, the rig's size). Never throws on bad images:
  /// FrameStatus::kInvalidFrame with a message, or kOk with detected = false and the
  /// reason in `message`. Fills FrameEstimate's H_T_M, fitness, detected, status, message,
  /// mask_s and total_s; generations and evaluations stay 0, refined false, ga_* unset.
  FrameEstimate ProcessFrame(const cv::Mat& left_bgr, const cv::Mat& right_bgr,
                             BlobDetail* detail = nullptr);

  /// Nothing to forget (no state between frames); for interface symmetry.
  void Reset() {}

  const BlobEstimatorOptions& options() const { return options_; }
  const FitnessFunction& fitness() const { return fitness_; }
  /// Colour codes of the last valid frame.
  const vision::StereoCodes& codes() const { return codes_; }

 private:
  geometry::StereoRig rig_;
  marker::MarkerModel marker_;
  BlobEstimatorOptions options_;
  FitnessFunction fitness_;
  vision::HueMasker masker_;
  vision::StereoCodes codes_;
  cv::Mat plane_, labels_, stats_, centroids_;  ///< scratch of the component labelling

  struct ColourBlob;
  /// The components of sphere `sphere`'s colour bit in camera `camera` (0 left, 1 right) of
  /// the last codes at least min_area_px large, largest first (the left: only the
  /// candidates_per_colour largest).
  std::vector<ColourBlob> ColourBlobs(int sphere, int camera);
};

}  // namespace stereodock::estimation
