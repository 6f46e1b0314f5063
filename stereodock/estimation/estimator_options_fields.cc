// The field tables of EstimatorOptions' own members, MotionPredictionOptions and
// IdealViewOptions (docs/fitness.md §2a, §3a, docs/occlusion.md have what they decide).
#include "stereodock/estimation/estimator_options_fields.h"

namespace stereodock::estimation {

const params::Table<EstimatorOptions>& EstimatorOptionsFields() {
  using params::Range;
  using O = EstimatorOptions;
  static const params::Table<O> table = {
      params::Number<O>("detection_threshold", &O::detection_threshold, "F", Range::OpenClosed(-1, 1),
                        "detected when F ≥ this (paper §6.2)")
          .NotInFile(),
      params::Flag<O>("refine_enabled", &O::refine_enabled, "run the refinement after the GA; a scenario sets it with `estimator.refine`")
          .NotInFile(),
      params::Number<O>("refine_min_fitness", &O::refine_min_fitness, "F", Range::OpenClosed(-1, 1),
                        "the refinement runs when the GA's best reaches this (or `detection_threshold` if lower); "
                        "detection still needs the refined F ≥ `detection_threshold`. Below 0.5 so that a cold-start "
                        "GA pose on two of three spheres (one hidden: F ≤ ~0.65, often 0.4–0.5 after 10 frames) gets "
                        "its partial pose (docs/occlusion.md)")
          .NotInFile(),
      params::Number<O>("unconfirmed_detection_threshold", &O::unconfirmed_detection_threshold, "F", Range::Closed(0, 1),
                        "with refinement on: a pose the refinement could not confirm counts as detected only at F ≥ "
                        "this (unconfirmed GA poses at F 0.5–0.8 were 21–36 mm off in the closed-loop runs, up to "
                        "115 mm beyond x_max)")
          .NotInFile(),
      params::Number<O>("partial_missing_min_fitness", &O::partial_missing_min_fitness, "f", Range::Closed(-1, 1),
                        "a refined pose resting on all spheres but one (one occluded, docs/occlusion.md) is accepted "
                        "only when the left-out sphere's own term at that pose (mean of both cameras) is ≥ this: its "
                        "place may show nothing of its colour (hidden) or part of it, not its colour around an empty "
                        "place")
          .NotInFile(),
      params::Number<O>("partial_missing_max_other", &O::partial_missing_max_other, "f", Range::Closed(-1, 1),
                        "... and every other sphere's own term at the left-out sphere's predicted place is ≤ this "
                        "(another marker colour filling that place contradicts the pose)")
          .NotInFile(),
      params::Number<O>("boundary_margin_fraction", &O::boundary_margin_fraction, "fraction of each range",
                        Range::ClosedOpen(0, 0.5),
                        "a best pose within this fraction of the x, y or z range from the box's edge is not "
                        "\"detected\" (`FrameEstimate::on_boundary`): the marker is then most likely outside the box "
                        "(e.g. beyond x = 1.0 m while approaching). At the default: 8 mm in x and y, 4 mm in z")
          .NotInFile(),
      params::Integer<O>("threads", &O::threads, "–", Range::Closed(1, 64),
                         "OpenMP threads evaluating one generation; a scenario sets it with `estimator.threads`")
          .NotInFile(),
  };
  return table;
}

const params::Table<MotionPredictionOptions>& MotionPredictionFields() {
  using params::Range;
  using O = MotionPredictionOptions;
  static const params::Table<O> table = {
      params::Flag<O>("enabled", &O::enabled,
                      "motion prediction: the pose extrapolated at constant twist from the last two detections "
                      "replaces the population's worst individual before each GA step (docs/fitness.md §3a); a "
                      "scenario sets it with `estimator.motion_prediction`")
          .NotInFile(),
      params::Number<O>("max_gap_s", &O::max_gap_s, "s", Range::Above(0),
                        "both detections and the new frame must each be at most this far apart, else nothing is "
                        "predicted")
          .NotInFile(),
      params::Number<O>("frame_period_s", &O::frame_period_s, "s", Range::Above(0),
                        "the frame interval assumed when `ProcessFrame` gets no frame time (1/30)")
          .NotInFile(),
  };
  return table;
}

const params::Table<IdealViewOptions>& IdealViewFields() {
  using params::Range;
  using O = IdealViewOptions;
  static const params::Table<O> table = {
      params::Number<O>("max_scale", &O::max_scale, "–", Range::Closed(1, 4),
                        "a distorted rig is scored on ideal pinhole views holding each image's undistorted footprint "
                        "(docs/fitness.md §2a), at most this many times the image per axis; no effect on an "
                        "undistorted rig")
          .NotInFile(),
      params::Number<O>("max_half_angle_deg", &O::max_half_angle_deg, "deg", Range{10, 89, true, true},
                        "... and reaching at most this far off the optical axis along x and along y (the "
                        "footprint's box is clipped at tan of it)")
          .NotInFile(),
  };
  return table;
}

}  // namespace stereodock::estimation
