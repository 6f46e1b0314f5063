// Estimator selection: name parsing and the AnyEstimator wrapper.
#include "stereodock/estimation/estimator_select.h"

#include <stdexcept>

namespace stereodock::estimation {

const char* EstimatorKindName(EstimatorKind kind) {
  switch (kind) {
    case EstimatorKind::kRmga: return "rmga";
    case EstimatorKind::kBlob: return "blob";
  }
  return "unknown";
}

bool TryParseEstimatorKind(const std::string& name, EstimatorKind* kind) {
  for (EstimatorKind k : {EstimatorKind::kRmga, EstimatorKind::kBlob}) {
    if (name == EstimatorKindName(k)) {
      *kind = k;
      return true;
    }
  }
  return false;
}

EstimatorKind ParseEstimatorKind(const std::string& name) {
  EstimatorKind k = EstimatorKind::kRmga;
  if (!TryParseEstimatorKind(name, &k))
    throw std::invalid_argument("unknown estimator '" + name + "' (expected rmga or blob)");
  return k;
}

AnyEstimator::AnyEstimator(const geometry::StereoRig& rig, const marker::MarkerModel& marker,
                           const EstimatorOptions& options, std::uint64_t seed)
    : kind_(EstimatorKind::kRmga),
      rmga_(std::make_unique<PoseEstimator>(rig, marker, options, seed)) {}

AnyEstimator::AnyEstimator(const geometry::StereoRig& rig, const marker::MarkerModel& marker,
                           const BlobEstimatorOptions& options)
    : kind_(EstimatorKind::kBlob), blob_(std::make_unique<BlobEstimator>(rig, marker, options)) {}

AnyEstimator AnyEstimator::Make(EstimatorKind kind, const geometry::StereoRig& rig,
                                const marker::MarkerModel& marker,
                                const EstimatorOptions& rmga_options,
                                const BlobEstimatorOptions& blob_options, std::uint64_t seed) {
  if (kind == EstimatorKind::kBlob) {
    BlobEstimatorOptions b = blob_options;
    b.mask = rmga_options.mask;  // one colour model for both (estimator.colour_masks)
    return AnyEstimator(rig, marker, b);
  }
  return AnyEstimator(rig, marker, rmga_options, seed);
}

AnyEstimator::AnyEstimator(AnyEstimator&&) noexcept = default;
AnyEstimator& AnyEstimator::operator=(AnyEstimator&&) noexcept = default;
AnyEstimator::~AnyEstimator() = default;

FrameEstimate AnyEstimator::ProcessFrame(const cv::Mat& left_bgr, const cv::Mat& right_bgr,
                                         const FrameBudget& budget, double time_s) {
  if (rmga_) return rmga_->ProcessFrame(left_bgr, right_bgr, budget, time_s);
  std::string why;
  if (!budget.IsValid(&why)) {
    FrameEstimate out;
    out.message = why;
    return out;
  }
  return blob_->ProcessFrame(left_bgr, right_bgr);
}

void AnyEstimator::Reset() {
  if (rmga_) rmga_->Reset();
  if (blob_) blob_->Reset();
}

double AnyEstimator::detection_threshold() const {
  return rmga_ ? rmga_->options().detection_threshold : blob_->options().detection_threshold;
}

const FitnessFunction& AnyEstimator::fitness() const {
  return rmga_ ? rmga_->fitness() : blob_->fitness();
}

const vision::StereoCodes& AnyEstimator::codes() const {
  return rmga_ ? rmga_->codes() : blob_->codes();
}

}  // namespace stereodock::estimation
