// The per-frame pose estimator: colour codes of a stereo pair, then the RM-GA on the
// fitness (population kept between frames), then the optional refinement. Fed one
// stereo frame at a time; never sees ground truth; never throws on a bad frame (it
// returns a status the caller acts on, docs/style.md "Errors").
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include "stereodock/estimation/fitness.h"
#include "stereodock/estimation/ideal_view.h"
#include "stereodock/estimation/refine.h"
#include "stereodock/estimation/search_space.h"
#include "stereodock/optim/rmga.h"

namespace stereodock::estimation {

/// Motion prediction (beyond the paper; docs/fitness.md "3a"): before a frame's GA step,
/// the pose extrapolated from the last two detected frames at constant velocity (the same
/// rigid motion in H per second) takes the place of the population's worst individual. The
/// GA rescoring it decides whether it is any good: a wrong prediction costs one individual.
/// The carried population alone follows image motion of only a few pixels per frame; a yaw
/// push of the paper's 15 deg/s moves the marker by ~12 mm (~10 px) per frame at 0.6 m.
struct MotionPredictionOptions {
  bool enabled = true;
  /// The two detections and this frame must each be at most this far apart (s), else
  /// nothing is predicted (a dropped or slow frame, a marker lost in between).
  double max_gap_s = 0.1;
  /// Frame interval assumed when ProcessFrame is called without a frame time, s.
  double frame_period_s = 1.0 / 30.0;

  bool IsValid(std::string* why) const;
};

struct EstimatorOptions {
  SearchSpace space;
  optim::RmgaOptions ga;
  FitnessOptions fitness;
  RefineOptions refine;
  /// Colour masks: adapted to the water once per frame by default (docs/colour.md);
  /// mask.adaptive = false keeps the marker file's fixed gates (docs/files.md).
  vision::MaskOptions mask;
  bool refine_enabled = true;
  double detection_threshold = 0.5;  ///< F >= this means "detected" (paper §6.2)
  /// The refinement runs when the GA's best has F >= this (or >= detection_threshold if
  /// that is lower); the refined pose must still reach detection_threshold to be detected. Below 0.5 so that
  /// a GA pose matching two of three spheres roughly (one sphere hidden: F <= ~0.65, on a
  /// cold start often 0.4-0.5) gets its partial pose (docs/occlusion.md).
  double refine_min_fitness = 0.4;
  /// A best pose within this fraction of the search range from the box's edge in x, y or z
  /// is not "detected": the true optimum is then most likely outside the box (e.g. the
  /// marker still beyond x_max while approaching) and the pose is clamped, not measured.
  double boundary_margin_fraction = 0.01;
  /// With refinement enabled, a pose the refinement could not confirm (spheres not
  /// localised, fit rejected) counts as detected only when F >= this. Measured over the 100
  /// closed-loop runs of docs/results.md: unconfirmed poses with F in 0.5-0.8 were off by
  /// 21-36 mm (median) and up to 115 mm (the marker beyond x_max, matched at the box's
  /// edge), with F >= 0.9 by 1.5 mm (median). Refinement off (the paper's GA alone): only
  /// detection_threshold applies.
  double unconfirmed_detection_threshold = 0.85;
  /// A refined pose resting on all spheres but one (RefineResult::partial(), one sphere
  /// occluded) is accepted only when the left-out sphere's own fitness term at that pose
  /// (mean over both cameras) is at least this: its place may show nothing of its colour
  /// (hidden) or part of it (partly hidden), but not its colour around an empty place (the
  /// sphere is elsewhere, the pose is wrong). Valid [-1, 1]. docs/occlusion.md.
  double partial_missing_min_fitness = -0.2;
  /// ... and when no other sphere's colour fills that place: the fitness term of every
  /// other sphere there must be at most this (something of another marker colour where the
  /// sphere should be is not an occluder of this marker but another scene). Valid [-1, 1].
  double partial_missing_max_other = 0.5;
  int threads = 1;                   ///< threads evaluating one generation (OpenMP)
  MotionPredictionOptions prediction;
  /// A rig with lens distortion is scored on ideal pinhole views of its cameras
  /// (docs/fitness.md §2a); their bounds. No effect on an undistorted rig.
  IdealViewOptions ideal_view;

  bool IsValid(std::string* why) const;
};

/// How long one frame may search. Exactly one of the two is used: a fixed generation
/// count (reproducible) when generations > 0, else the wall-clock budget.
struct FrameBudget {
  int generations = 0;      ///< fixed count of GA generations per frame
  double budget_s = 0.033;  ///< whole-frame budget (masks + GA + refinement), s

  static FrameBudget Generations(int n) { return {n, 0.0}; }
  static FrameBudget Seconds(double s) { return {0, s}; }
  bool IsValid(std::string* why) const;
};

enum class FrameStatus {
  kOk,            ///< frame processed (the marker may or may not be detected)
  kInvalidFrame,  ///< empty, wrong type or wrong size: nothing estimated
};
const char* FrameStatusName(FrameStatus s);

/// Result of one frame.
struct FrameEstimate {
  FrameStatus status = FrameStatus::kInvalidFrame;
  std::string message;          ///< why the frame was invalid, or why refinement failed
  geometry::Isometry3 H_T_M = geometry::Isometry3::Identity();  ///< best pose
  double fitness = 0.0;         ///< F at H_T_M
  bool detected = false;        ///< fitness >= detection threshold
  int generations = 0;          ///< GA generations run this frame
  long evaluations = 0;         ///< fitness evaluations this frame
  geometry::Isometry3 ga_H_T_M = geometry::Isometry3::Identity();  ///< the GA's own best
  double ga_fitness = 0.0;
  bool refined = false;         ///< H_T_M comes from the refinement
  /// Spheres whose centres the refined pose rests on (bit i: sphere i; 0 when not refined).
  /// All bits: a full pose; one missing: a partial pose (that sphere hidden or rejected).
  std::uint32_t spheres_used = 0;
  bool on_boundary = false;     ///< H_T_M lies at the search box's edge (not detected)
  /// A pose predicted from the last two detections was put into the population this frame.
  bool predicted = false;
  /// Every fitness of this frame (the GA's, the refined pose's, the detection's) was scored
  /// on the ideal pinhole views of a distorted rig's codes (docs/fitness.md §2a), the fast
  /// path; false on an undistorted rig, whose codes are scored as they are.
  bool ideal_view = false;
  /// Per marker sphere, the fraction of its silhouette's inner sample points (the fitness
  /// pattern's) that show its colour at H_T_M, in the camera where that fraction is smaller;
  /// only the first marker.size() entries are set.
  std::array<double, marker::MarkerModel::kMaxSpheres> sphere_cover{};
  /// The smallest of `sphere_cover`. A marker in view has every sphere at least partly on its
  /// colour in both cameras, even through a pose clamped to the search box; coloured things
  /// that a pose happens to lay one or two spheres on leave another on nothing
  /// (docs/control.md, "A second test for the hold"). 0 for an invalid frame.
  double weakest_sphere_cover = 0.0;
  double mask_s = 0.0, ga_s = 0.0, refine_s = 0.0, total_s = 0.0;  ///< timings, s
  double remap_s = 0.0;  ///< of which in mask_s: the remap into the ideal views, s (0 if none)
};

class PoseEstimator {
 public:
  /// Throws std::invalid_argument when options, rig or marker are invalid. `clock`: where a
  /// FrameBudget::Seconds budget and the timings of FrameEstimate are read (empty: the real
  /// std::chrono::steady_clock); the same clock decides when the GA stops
  /// (optim::StopRule::clock). Tests pass a fake clock to make a time budget exact.
  PoseEstimator(const geometry::StereoRig& rig, const marker::MarkerModel& marker,
                const EstimatorOptions& options, std::uint64_t seed, optim::TimeSource clock = {});

  /// Process one stereo frame (BGR, CV_8UC3, the rig's size). `time_s`: when the frame was
  /// captured, in any clock that increases (s); used only by the motion prediction. Without
  /// it (NaN), frames are taken to be `prediction.frame_period_s` apart.
  FrameEstimate ProcessFrame(const cv::Mat& left_bgr, const cv::Mat& right_bgr,
                             const FrameBudget& budget,
                             double time_s = std::numeric_limits<double>::quiet_NaN());

  /// Forget the tracked population and the motion history (e.g. after a long loss of the
  /// marker).
  void Reset();

  /// The fitness every candidate is scored with: through the ideal rig of a distorted rig
  /// (IdealView::rig()), through the rig itself otherwise. fitness().Evaluate(codes(), T) is
  /// F as the estimator sees it.
  const FitnessFunction& fitness() const { return fitness_; }
  const optim::Rmga& ga() const { return ga_; }
  const EstimatorOptions& options() const { return options_; }
  /// The colour codes fitness() scores, of the last valid frame: the ideal views' of a
  /// distorted rig, else the cameras' own.
  const vision::StereoCodes& codes() const { return ideal_.active() ? ideal_codes_ : codes_; }
  /// The cameras' own colour codes of the last valid frame (what the refinement's edges read).
  const vision::StereoCodes& camera_codes() const { return codes_; }
  /// Evaluate a batch of candidate vectors on the last frame's codes (uses `threads`).
  void EvaluateCandidates(const double* params, int count, double* fitness) const;

 private:
  geometry::StereoRig rig_;
  marker::MarkerModel marker_;
  EstimatorOptions options_;
  IdealView ideal_;  ///< before fitness_, which is built on its rig
  FitnessFunction fitness_;
  optim::Rmga ga_;
  vision::HueMasker masker_;
  vision::StereoCodes codes_;        ///< the cameras' own
  vision::StereoCodes ideal_codes_;  ///< remapped into the ideal views (distorted rigs)
  optim::TimeSource clock_;         ///< empty: std::chrono::steady_clock::now
  double refine_reserve_s_ = 0.0;  ///< running estimate of the refinement's duration
  /// The last two detections (index 1 the newer) with their frame times, for the prediction;
  /// `history_size_` of them are valid (counted from index 1).
  struct Detection {
    geometry::Isometry3 H_T_M = geometry::Isometry3::Identity();
    double time_s = 0.0;
  };
  std::array<Detection, 2> history_{};
  int history_size_ = 0;
  double last_time_s_ = std::numeric_limits<double>::quiet_NaN();  ///< previous frame's time
  /// Put the predicted pose for a frame at `time_s` into the population; true if it did.
  bool InjectPrediction(double time_s);
  /// The current time on `clock_`.
  std::chrono::steady_clock::time_point Now() const;
};

/// The pose at `t` of a marker seen at `a` (time t_a) and `b` (t_b > t_a), moving with the
/// same rigid motion in H per second (constant twist): (b · a⁻¹)^s · b with
/// s = (t − t_b) / (t_b − t_a) (geometry::PowerOfMotion).
geometry::Isometry3 ExtrapolatePose(const geometry::Isometry3& a, double t_a,
                                    const geometry::Isometry3& b, double t_b, double t);

}  // namespace stereodock::estimation
