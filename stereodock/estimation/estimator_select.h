// Choosing the pose estimator of a run: the paper's RM-GA (PoseEstimator, docs/fitness.md §3) or the
// classical blob + triangulation baseline (BlobEstimator, docs/baseline.md). AnyEstimator
// holds either behind the one per-frame call, so that the simulator and the CLI can switch
// with a name from the command line or a scenario file.
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include "stereodock/estimation/blob_estimator.h"
#include "stereodock/estimation/pose_estimator.h"

namespace stereodock::estimation {

enum class EstimatorKind {
  kRmga,  ///< "rmga": RM-GA on the model fitness (+ refinement), PoseEstimator
  kBlob,  ///< "blob": colour blobs, triangulation, Umeyama, BlobEstimator
};

/// "rmga" or "blob".
const char* EstimatorKindName(EstimatorKind kind);
/// Parses "rmga" or "blob" (exact, lower case). Throws std::invalid_argument naming the
/// accepted values otherwise (callers reading files wrap it into an InputError).
EstimatorKind ParseEstimatorKind(const std::string& name);
/// As ParseEstimatorKind, without throwing: false (and *kind untouched) on an unknown name.
bool TryParseEstimatorKind(const std::string& name, EstimatorKind* kind);

/// Either estimator, owned. Not copyable; movable.
class AnyEstimator {
 public:
  /// An RM-GA estimator (PoseEstimator(rig, marker, options, seed)).
  AnyEstimator(const geometry::StereoRig& rig, const marker::MarkerModel& marker,
               const EstimatorOptions& options, std::uint64_t seed);
  /// A blob estimator (BlobEstimator(rig, marker, options)).
  AnyEstimator(const geometry::StereoRig& rig, const marker::MarkerModel& marker,
               const BlobEstimatorOptions& options);
  /// The estimator of `kind`, built from the options of that kind (the other's ignored),
  /// except the colour masks: both estimators use `rmga_options.mask`.
  /// Throws std::invalid_argument on invalid options, as the constructors do.
  static AnyEstimator Make(EstimatorKind kind, const geometry::StereoRig& rig,
                           const marker::MarkerModel& marker, const EstimatorOptions& rmga_options,
                           const BlobEstimatorOptions& blob_options, std::uint64_t seed);

  AnyEstimator(AnyEstimator&&) noexcept;
  AnyEstimator& operator=(AnyEstimator&&) noexcept;
  ~AnyEstimator();

  /// One stereo frame. `budget` drives the RM-GA; the blob estimator has no search and
  /// ignores it (an invalid budget is still reported as kInvalidFrame by either, so a
  /// caller's mistake does not depend on the kind). `time_s`: the frame's capture time,
  /// for the RM-GA's motion prediction (PoseEstimator::ProcessFrame).
  FrameEstimate ProcessFrame(const cv::Mat& left_bgr, const cv::Mat& right_bgr,
                             const FrameBudget& budget,
                             double time_s = std::numeric_limits<double>::quiet_NaN());
  /// Forget tracked state (the GA population; nothing for the blob estimator).
  void Reset();

  EstimatorKind kind() const { return kind_; }
  /// F >= this means detected (EstimatorOptions or BlobEstimatorOptions).
  double detection_threshold() const;
  /// The model fitness both report (the same function, docs/fitness.md §2).
  const FitnessFunction& fitness() const;
  /// Colour codes of the last valid frame.
  const vision::StereoCodes& codes() const;
  /// The held estimator, or nullptr when it is the other kind.
  PoseEstimator* rmga() { return rmga_.get(); }
  const PoseEstimator* rmga() const { return rmga_.get(); }
  BlobEstimator* blob() { return blob_.get(); }
  const BlobEstimator* blob() const { return blob_.get(); }

 private:
  EstimatorKind kind_;
  std::unique_ptr<PoseEstimator> rmga_;
  std::unique_ptr<BlobEstimator> blob_;
};

}  // namespace stereodock::estimation
