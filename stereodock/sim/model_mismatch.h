// Model mismatch (issue 16): the estimator's copy of the stereo calibration and of the marker
// model made to differ from the true ones that the renderer uses, as a checkerboard
// calibration and a built marker differ from the real rig and marker. The closed loop
// (sim/closed_loop.cc) and the robustness sweep (report/sweep.cc) build the estimator from
// EstimatorRig / EstimatorMarker and render with the truth. docs/mismatch.md has the figures.
//
// The left camera is where both rigs agree: the estimator's frame H' (midpoint of *its*
// camera centres, left-camera axes, docs/frames.md) is the true H moved by half the change of
// the right camera's centre; EstimatorFrame_T_H gives that transform. Errors are reported
// against the true H (docs/mismatch.md "Which H").
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "stereodock/geometry/stereo_rig.h"
#include "stereodock/marker/marker_model.h"

namespace stereodock::sim {

/// How the estimator's calibration differs from the true rig. Zero everywhere: the same rig.
struct CalibrationMismatch {
  /// Relative focal-length error of both cameras, fx and fy: f_est = f (1 + e). 0.01 = +1 %.
  double focal_error_rel = 0.0;
  /// Per camera, added to focal_error_rel (left, right).
  double focal_error_left_rel = 0.0, focal_error_right_rel = 0.0;
  /// Principal-point offsets (Δcx, Δcy) in px per camera: c_est = c + Δ.
  geometry::Vec2 principal_point_error_left_px = geometry::Vec2::Zero();
  geometry::Vec2 principal_point_error_right_px = geometry::Vec2::Zero();
  /// Baseline error along T, m: T_est = T (1 + e / |T|) (the right camera's centre moves
  /// along the baseline; the left camera stays).
  double baseline_error_m = 0.0;
  /// The right camera turned about its own y axis (the image's vertical, y_R down) through its
  /// centre, rad: R_est = Ry(e)ᵀ R, T_est = Ry(e)ᵀ T, so its centre stays. Positive turns the
  /// estimator's right camera towards starboard (outwards, away from the left camera: a
  /// toe-out), which makes the estimated depth larger; a toe-in error is negative.
  double rotation_error_rad = 0.0;
  /// Fraction 0..1 of the lens distortion the estimator ignores: its coefficients are the
  /// true ones × (1 − fraction); 1 = the pinhole model (all coefficients zero).
  double distortion_ignored_fraction = 0.0;

  bool IsZero() const;
  /// Finite values within the scenario reader's ranges; `field` is the key below
  /// `mismatch.calibration.` on failure.
  bool IsValid(std::string* field, std::string* why) const;
  /// True when the perturbed rig of `truth` is a rig (positive focal lengths and baseline).
  bool FitsRig(const geometry::StereoRig& truth, std::string* field, std::string* why) const;
};

/// How the estimator's marker model differs from the true marker. Zero: the same marker.
struct MarkerMismatch {
  /// Each sphere centre displaced by this distance (m, in M) in a direction drawn uniformly
  /// on the unit sphere, per sphere, by a std::mt19937_64 seeded with `seed` (or the run's seed).
  double sphere_center_error_m = 0.0;
  /// Given displacements (m, in M) per sphere, added to the drawn ones.
  struct Offset {
    std::string sphere;
    geometry::Vec3 offset_M = geometry::Vec3::Zero();
  };
  std::vector<Offset> sphere_center_offsets;
  double sphere_radius_error_m = 0.0;  ///< added to every sphere's radius, m
  double sphere_hue_error_deg = 0.0;   ///< added to every sphere's hue centre (wrapped to [0, 360)), deg
  /// Seeds the drawn directions; empty: the scenario's seed (so each run's marker differs).
  std::optional<std::uint64_t> seed;

  bool IsZero() const;
  /// Ranges, known sphere names and radii that stay positive; `field` below `mismatch.marker.`.
  bool IsValid(const marker::MarkerModel& truth, std::string* field, std::string* why) const;
};

struct ModelMismatch {
  CalibrationMismatch calibration;
  MarkerMismatch marker;
  bool IsZero() const { return calibration.IsZero() && marker.IsZero(); }
};

/// The estimator's rig: `truth` with the mismatch applied. A zero mismatch returns `truth`
/// itself (bit for bit). Throws std::invalid_argument when the result is no rig (FitsRig).
geometry::StereoRig EstimatorRig(const geometry::StereoRig& truth, const CalibrationMismatch& m);

/// The estimator's marker: `truth` with the mismatch applied; the drawn centre directions
/// come from m.seed, else `run_seed`. A zero mismatch returns `truth` itself.
marker::MarkerModel EstimatorMarker(const marker::MarkerModel& truth, const MarkerMismatch& m,
                                    std::uint64_t run_seed);

/// H'_T_H: maps true-H coordinates into the estimator's H' (both rigs share the left camera).
geometry::Isometry3 EstimatorFrame_T_H(const geometry::StereoRig& truth, const geometry::StereoRig& estimator);

}  // namespace stereodock::sim
