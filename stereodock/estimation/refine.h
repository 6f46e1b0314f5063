// Refinement after the RM-GA (beyond the paper; why, in docs/fitness.md §4), per sphere:
//  1. acquisition: if the sphere's own fitness at the GA's pose is low (the GA sits on a
//     side peak), a multi-resolution grid search of that sphere's 3D centre alone in a box
//     around the GA's prediction;
//  2. a dense sampling of its colour mask along the normals of its predicted silhouette in
//     both cameras (sub-pixel edge points) and a robust fit of its 3D centre so that the
//     edge rays are tangent to the sphere;
// then the marker pose is fitted to the refined centres (Umeyama, or yaw-only in 4-DoF).
// When one sphere cannot be localised (occluded) or its centre does not fit the others,
// the pose rests on the remaining spheres: with two left, their centres fix five degrees
// of freedom and the turn about their axis comes from a prior (docs/occlusion.md).
// The GA stays the global search and the tracker.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "stereodock/common/tone_curve.h"
#include "stereodock/estimation/fitness.h"

namespace stereodock::estimation {

/// Where a pose resting on two sphere centres takes its turn about their axis from.
enum class PartialRoll {
  kLevel,    ///< the turn that brings the marker's z_M closest to z_H (roll = pitch = 0 of
             ///< docking; exact in 4-DoF, where only yaw is free anyway)
  kInitial,  ///< the turn closest to the initial (GA's) rotation
};
const char* PartialRollName(PartialRoll r);

struct RefineOptions {
  int profile_directions = 72;     ///< normals sampled around each silhouette
  double profile_step_px = 0.5;    ///< sampling step along a normal, px
  double window_fraction = 0.5;    ///< first search half-width / projected radius
  double window_min_px = 3.0;      ///< smallest search half-width, px
  int iterations = 3;              ///< edge search + fit rounds (window halves each round)
  double converged_m = 1e-4;       ///< stop after a round (not the first) moving a centre less
  double huber_px = 0.75;          ///< robust loss threshold on tangent residuals, px
  /// Move each edge point of the mask to the half-way point of the colour profile across it
  /// (when the camera images are given; docs/fitness.md §4, "Colour edges").
  bool colour_edges = true;
  double colour_edge_window_fraction = 0.35;  ///< profile half-width / the sphere's image radius
  double colour_edge_min_px = 1.5;            ///< profile half-width limits, px
  double colour_edge_max_px = 3.0;
  double colour_edge_min_contrast_dn = 10.0;  ///< |inside - outside colour| below this: keep the mask's point
  double colour_edge_max_shift_px = 1.5;      ///< a larger move: keep the mask's point
  /// The cameras' tone curves (left, right; photometric calibration, docs/fitness.md §4, 2a
  /// "The camera's tone curve"): the colour profiles are decoded to linear light, where a
  /// half-covered pixel holds the mean of its two colours; in gamma-encoded values that mean
  /// lies nearer the brighter colour and the half-way point moves towards the darker side.
  /// The contrast and clipping gates stay on the encoded values (the sensor's noise and
  /// range). Linear (no decoding) by default.
  std::array<ToneResponse, 2> camera_tone{};
  /// The half-way point between local plateaus: after the transition is found between the
  /// profile's outer quarters, this many times the plateaus are taken again just beside it,
  /// `gap` px from the crossing on either side and `width` px wide, and the crossing found
  /// between them (0: the outer quarters only). The gap is a sharp edge's transition
  /// half-width: a pixel's footprint (½ px) and the bilinear sampling's (½ px).
  int colour_edge_local_passes = 2;
  double colour_edge_plateau_gap_px = 1.0;
  double colour_edge_plateau_width_px = 0.5;
  /// The limb (docs/fitness.md §4, 2a "The limb"): a sphere's shading darkens steeply
  /// towards its outline (Lambertian: I = A + B·√t at t px inside), so the sphere's part of
  /// the half-covered pixel is darker than the local inside plateau and the half-way point
  /// lies inside the outline. Where the outside beside the crossing is as flat as beside a
  /// sharp edge (a Gaussian edge of σ = the gap), B is the inside's rise from the local
  /// plateau to one gap deeper beyond the mirrored outside's change (a symmetric blur changes
  /// both sides alike), and the crossing is found again with the inside plateau darkened to
  /// the half-covered pixel's. The darkening is the median over ±`neighbours` directions
  /// around the outline, clamped to [0, `max`] (a fraction of the inside plateau). Off by
  /// default: it helps on our renderer's key light but moves the independent validation
  /// set's depth errors further the same way in every case (docs/fitness.md, "The limb").
  bool colour_edge_limb = false;
  double colour_edge_limb_max = 0.5;
  int colour_edge_limb_neighbours = 4;
  /// Where the blend model does not hold, a sphere keeps the mask's edges in both cameras
  /// (docs/fitness.md §4, 2a): when in either camera its mask's outline is smeared (the
  /// second harmonic of the mask's edge offsets around it above this × the colour profile's
  /// half-width: a directional blur wider than the profile holds) ...
  double colour_edge_max_smear = 0.3;
  double colour_edge_clip_dn = 250.0;         ///< ... or a plateau channel at or above this DN
  double colour_edge_max_clipped = 0.25;      ///< is clipped in more than this fraction of its profiles
  bool fit_radius = true;          ///< let each sphere's apparent radius float (absorbs
                                   ///< uniform mask erosion or dilation)
  double radius_prior_sigma = 0.05;///< prior std-dev of the log radius scale
  int min_edges_per_camera = 12;   ///< a sphere needs this many edge points in each camera
  double max_correction_m = 0.02;  ///< edge fit moving a centre farther than this: reject
  double acquire_below = 0.85;     ///< sphere fitness below this triggers acquisition
  double acquire_lateral_m = 0.04; ///< acquisition box half-width in y_H and z_H, m
  double acquire_depth_m = 0.06;   ///< acquisition box half-width in x_H, m
  int acquire_grid = 9;            ///< grid points per axis and level
  int acquire_levels = 3;          ///< grid levels (each spans 2 cells of the previous)
  double max_fit_rms_m = 0.004;    ///< rigid-fit RMS above this (centres inconsistent with
                                   ///< the marker's geometry): reject
  // Pose from all spheres but one (docs/occlusion.md).
  bool partial_pose = true;        ///< allow a pose from all spheres but one
  double partial_min_coverage = 0.6;  ///< each sphere of a partial pose: edge points on at
                                   ///< least this fraction of the profile directions in each
                                   ///< camera (a wholly visible sphere has ~1)
  double partial_max_rms_px = 0.5; ///< each sphere of a partial pose: tangent RMS at most
                                   ///< max(this, partial_max_rms_frac x its image radius)
  /// The same limit relative to the sphere's radius in the image (px per px): a visible
  /// sphere's RMS grows with its size (0.3 px at 0.6 m, 0.5-0.63 px for the red sphere at
  /// 0.39-0.42 m, where a fixed 0.5 px refused every two-sphere pose close in).
  double partial_max_rms_frac = 0.04;
  double partial_pair_tol_m = 0.003; ///< two-sphere pose: the centres' distance within this
                                   ///< of the model's
  double partial_max_tilt_deg = 5.0; ///< two-sphere pose: the measured axis's elevation
                                   ///< within this of the model axis's on a level marker
                                   ///< (roll = pitch = 0), deg
  PartialRoll partial_roll = PartialRoll::kLevel;  ///< turn about the two centres' axis
  /// Two-sphere pose: take the turn about the pair's axis from the left-out sphere's visible
  /// edges where it shows enough of its silhouette (hidden in one image, partly visible in
  /// the other), instead of the prior alone (docs/occlusion.md "The turn from a partly
  /// visible sphere").
  bool partial_turn_from_missing = true;
  double partial_turn_max_deg = 40.0;     ///< turns searched: +-this from the prior, deg
  int partial_turn_min_edges = 12;        ///< boundary pixels along, and sub-pixel edges on, the
                                          ///< turned sphere's silhouette (each camera summed)
  double partial_turn_max_outside_fraction = 0.2;  ///< edges farther than huber_px outside the
                                          ///< turned silhouette: at most this fraction

  bool IsValid(std::string* why) const;
};

/// Outcome of refining one frame.
struct RefineResult {
  bool ok = false;
  std::string why_failed;                  ///< empty when ok
  geometry::Isometry3 H_T_M = geometry::Isometry3::Identity();
  std::vector<geometry::Vec3> centers_H;   ///< refined sphere centres, m
  std::vector<bool> sphere_ok;             ///< per sphere: enough edges and converged
  std::vector<int> edge_points;            ///< per sphere, both cameras together
  std::vector<double> rms_px;              ///< per sphere, RMS tangent residual, px
  std::vector<bool> acquired;              ///< per sphere: the local search ran
  std::vector<double> coverage;            ///< per sphere: edge points / profile directions,
                                           ///< the smaller of the two cameras
  double fit_rms_m = 0.0;                  ///< RMS of the rigid fit of the centres, m
  std::uint32_t spheres_used = 0;          ///< bit i: sphere i's centre entered the pose
  int missing = -1;                        ///< partial pose: the sphere left out, else -1
  bool turn_from_missing = false;          ///< two-sphere pose turned by the left-out sphere's edges
  bool partial() const { return missing >= 0; }
};

/// Number of bits set in a sphere mask.
int SpheresUsedCount(std::uint32_t mask);

/// Refines `initial_H_T_M` on one frame's colour codes. Never throws on bad images;
/// returns ok = false with a reason instead.
///
/// The scores (which spheres need acquisition, the acquisition's search) come from `fitness`
/// on `fitness_codes`; the sub-pixel silhouette edges and the tangent-cone fit read each
/// camera's own `codes` through `rig`'s exact lens model. `rig` and fitness.rig() must have
/// the same extrinsics (the same H): for a distorted rig the fitness is the ideal view's
/// (estimation/ideal_view.h), for an undistorted one both are the same. With `images` (the
/// frame's BGR images, left and right, at `codes`' size) each edge point of the masks is
/// moved to the half-way point of the colour profile across it (RefineOptions::colour_edges).
RefineResult RefinePose(const FitnessFunction& fitness, const vision::StereoCodes& fitness_codes,
                        const geometry::StereoRig& rig, const vision::StereoCodes& codes,
                        const geometry::Isometry3& initial_H_T_M, const RefineOptions& options,
                        bool yaw_only, const std::array<cv::Mat, 2>* images = nullptr);
/// As above with fitness.rig() and one set of codes for both.
RefineResult RefinePose(const FitnessFunction& fitness, const vision::StereoCodes& codes,
                        const geometry::Isometry3& initial_H_T_M, const RefineOptions& options,
                        bool yaw_only, const std::array<cv::Mat, 2>* images = nullptr);

/// Rigid fit H_T_M taking the model centres onto `centers_H` (least squares); with
/// `yaw_only` the rotation is restricted to a turn about z_H.
geometry::Isometry3 FitMarkerPose(const marker::MarkerModel& marker,
                                  const std::vector<geometry::Vec3>& centers_H,
                                  bool yaw_only);

/// Pose from the centres of the spheres in `used` (bit i: sphere i; `centers_H` indexed
/// by sphere). Three or more: as FitMarkerPose on that subset. Two: the rotation takes the
/// model's axis between them onto the measured one, turned about it as `roll` says
/// (`initial_R` for kInitial); the translation puts the pair's midpoint on the measured
/// one; `yaw_only` fits a yaw-only rotation instead. Fewer than two: identity.
geometry::Isometry3 FitMarkerPoseSubset(const marker::MarkerModel& marker,
                                        const std::vector<geometry::Vec3>& centers_H,
                                        std::uint32_t used, bool yaw_only, PartialRoll roll,
                                        const geometry::Mat3& initial_R);

/// What one edge search saw of a sphere in one camera, for the colour edges' model check
/// (RefineOptions::colour_edge_max_smear, colour_edge_max_clipped).
struct SilhouetteEdgeStats {
  int edge_points = 0;         ///< points found (the returned vector's size)
  int clipped_profiles = 0;    ///< colour profiles with a plateau channel >= colour_edge_clip_dn
  double colour_half_px = 0.0; ///< the colour profiles' half-width (0: no colour profiles)
  /// Amplitude of the second harmonic of the mask's edge offsets from the predicted outline,
  /// against the normal's direction in the image, px (a least-squares fit of harmonics 0-2,
  /// so that directions without a point do not leak the mean offset into it). A directional
  /// blur of L px dilates the mask by ~L/2·|cos| along it: ~0.2·L; an ellipse predicted a
  /// little off in size or place has none.
  double mask_smear_px = 0.0;
  /// True when the profiles fit the colour edges' two-plateau blend model.
  bool ColourModelHolds(const RefineOptions& options) const;
};

/// Sub-pixel silhouette edge points of sphere `index` in one code image, searched along
/// the normals of the predicted ellipse of a sphere at `center_C` with radius `radius_m`;
/// with `bgr` (that camera's image) each point then moved to the colour profile's half-way
/// point. Returns pixel positions. Exposed for tests and overlays. `stats` (optional)
/// receives what the search saw (SilhouetteEdgeStats); `tone` is that camera's tone curve
/// (RefineOptions::camera_tone).
std::vector<geometry::Vec2> FindSilhouetteEdges(const geometry::PinholeCamera& camera,
                                                const cv::Mat& code, int index,
                                                const geometry::Vec3& center_C,
                                                double radius_m, double half_window_px,
                                                const RefineOptions& options,
                                                const cv::Mat* bgr = nullptr,
                                                SilhouetteEdgeStats* stats = nullptr,
                                                const ToneResponse& tone = {});

}  // namespace stereodock::estimation
