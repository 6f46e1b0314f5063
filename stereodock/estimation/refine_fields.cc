// The field table of RefineOptions (docs/fitness.md §4 and docs/occlusion.md have what these
// settings do).
#include "stereodock/estimation/refine_fields.h"

namespace stereodock::estimation {

const params::Table<RefineOptions>& RefineFields() {
  using params::Range;
  using O = RefineOptions;
  static const params::Table<O> table = {
      params::Integer<O>("profile_directions", &O::profile_directions, "normals per sphere and camera",
                         Range::AtLeast(8), "edge profiles around each silhouette"),
      params::Number<O>("profile_step_px", &O::profile_step_px, "px", Range::OpenClosed(0, 2),
                        "sampling step along a normal"),
      params::Number<O>("window_fraction", &O::window_fraction, "× projected radius", Range::Above(0),
                        "first search half-width (halved each round)"),
      params::Number<O>("window_min_px", &O::window_min_px, "px", Range::Above(0), "smallest search half-width"),
      params::Integer<O>("iterations", &O::iterations, "rounds", Range::AtLeast(1), "edge search + fit"),
      params::Number<O>("converged_m", &O::converged_m, "m", Range::AtLeast(0),
                        "stop after a round (not the first) that moves every centre less than this"),
      params::Number<O>("huber_px", &O::huber_px, "px", Range::Above(0),
                        "robust loss threshold on the tangent residuals"),
      params::Flag<O>("colour_edges", &O::colour_edges,
                      "move each mask edge point to the half-way point of the colour profile across it "
                      "(docs/fitness.md §4, 2a)"),
      params::Number<O>("colour_edge_window_fraction", &O::colour_edge_window_fraction, "× image radius",
                        Range::Above(0),
                        "the colour profile's half-width, within `colour_edge_min_px`, `colour_edge_max_px`"),
      params::Number<O>("colour_edge_min_px", &O::colour_edge_min_px, "px", Range::AtLeast(0.5),
                        "the profile's smallest half-width; at most `colour_edge_max_px`"),
      params::Number<O>("colour_edge_max_px", &O::colour_edge_max_px, "px", Range::AtLeast(0.5),
                        "the profile's largest half-width; at least `colour_edge_min_px`"),
      params::Number<O>("colour_edge_min_contrast_dn", &O::colour_edge_min_contrast_dn, "DN", Range::AtLeast(0),
                        "\\|inside − outside colour\\| below this: keep the mask's point"),
      params::Number<O>("colour_edge_max_shift_px", &O::colour_edge_max_shift_px, "px", Range::Above(0),
                        "a larger move: keep the mask's point"),
      params::Choice<O>("camera_tone_left", [](auto& o) -> auto& { return o.camera_tone[0].curve; },
                        {"linear", "srgb", "gamma"},
                        "the left camera's tone curve: the colour profiles are decoded to linear light with it "
                        "(docs/fitness.md §4, 2a \"The camera's tone curve\"); the simulator and sweeps use "
                        "the rendered one"),
      params::Number<O>("camera_tone_left_gamma", [](auto& o) -> auto& { return o.camera_tone[0].gamma; }, "–",
                        Range::Closed(0.2, 5), "with `camera_tone_left: gamma`: the encoding exponent is 1/this"),
      params::Choice<O>("camera_tone_right", [](auto& o) -> auto& { return o.camera_tone[1].curve; },
                        {"linear", "srgb", "gamma"}, "the right camera's tone curve"),
      params::Number<O>("camera_tone_right_gamma", [](auto& o) -> auto& { return o.camera_tone[1].gamma; }, "–",
                        Range::Closed(0.2, 5), "with `camera_tone_right: gamma`: the encoding exponent is 1/this"),
      params::Integer<O>("colour_edge_local_passes", &O::colour_edge_local_passes, "count", Range::Closed(0, 8),
                         "crossings found again between the local plateaus (0: between the profile's outer "
                         "quarters only)"),
      params::Number<O>("colour_edge_plateau_gap_px", &O::colour_edge_plateau_gap_px, "px", Range::AtLeast(0.25),
                        "the local plateaus' distance from the crossing (a sharp edge's transition "
                        "half-width: a pixel's footprint and the bilinear sampling's, ½ px each)"),
      params::Number<O>("colour_edge_plateau_width_px", &O::colour_edge_plateau_width_px, "px",
                        Range::AtLeast(0), "the local plateaus' width"),
      params::Flag<O>("colour_edge_limb", &O::colour_edge_limb,
                      "the limb's darkening of the inside plateau (docs/fitness.md §4, 2a \"The limb\"); off: "
                      "it helps on our renderer's key light but does not hold on the independent validation "
                      "set"),
      params::Number<O>("colour_edge_limb_max", &O::colour_edge_limb_max, "fraction", Range::ClosedOpen(0, 1),
                        "largest darkening, a fraction of the inside plateau"),
      params::Integer<O>("colour_edge_limb_neighbours", &O::colour_edge_limb_neighbours, "directions",
                         Range::Closed(1, 36),
                         "the darkening is the median over ± this many profiles around the outline"),
      params::Number<O>("colour_edge_max_smear", &O::colour_edge_max_smear, "–", Range::Above(0),
                        "where the blend model does not hold a sphere keeps the mask's edges: when its mask's "
                        "outline is smeared (second harmonic of the edge offsets above this × the colour "
                        "profile's half-width) ..."),
      params::Number<O>("colour_edge_clip_dn", &O::colour_edge_clip_dn, "DN", Range::OpenClosed(0, 255),
                        "... or a plateau channel at or above this DN (clipped) ..."),
      params::Number<O>("colour_edge_max_clipped", &O::colour_edge_max_clipped, "fraction", Range::Closed(0, 1),
                        "... in more than this fraction of its profiles"),
      params::Flag<O>("fit_radius", &O::fit_radius,
                      "apparent radius free (log scale, prior σ): absorbs uniform mask erosion or dilation"),
      params::Number<O>("radius_prior_sigma", &O::radius_prior_sigma, "–", Range::Above(0),
                        "prior std-dev of the log radius scale"),
      params::Integer<O>("min_edges_per_camera", &O::min_edges_per_camera, "points", Range::AtLeast(3),
                         "fewer in either camera: the sphere is not localised"),
      params::Number<O>("max_correction_m", &O::max_correction_m, "m", Range::Above(0),
                        "largest move across the line of sight (3× along it); farther: reject"),
      params::Number<O>("acquire_below", &O::acquire_below, "f", Range::Any(),
                        "sphere term below this: local search first"),
      params::Number<O>("acquire_lateral_m", &O::acquire_lateral_m, "m", Range::Above(0),
                        "local search half-width in y_H and z_H"),
      params::Number<O>("acquire_depth_m", &O::acquire_depth_m, "m", Range::Above(0),
                        "local search half-width in x_H"),
      params::Integer<O>("acquire_grid", &O::acquire_grid, "points", Range::AtLeast(3),
                         "local search grid points per axis and level"),
      params::Integer<O>("acquire_levels", &O::acquire_levels, "levels", Range::AtLeast(1),
                         "local search grid levels (each spans 2 cells of the previous)"),
      params::Number<O>("max_fit_rms_m", &O::max_fit_rms_m, "m", Range::Above(0),
                        "rigid fit of the centres worse than this (inconsistent with the marker's geometry): "
                        "reject"),
      params::Flag<O>("partial_pose", &O::partial_pose,
                      "when one sphere cannot be localised, or its centre does not fit the others, the pose "
                      "rests on the others (docs/occlusion.md); false: no pose (the behaviour before)"),
      params::Number<O>("partial_min_coverage", &O::partial_min_coverage, "fraction of `profile_directions`",
                        Range::Closed(0, 1),
                        "each sphere of a partial pose needs edge points on at least this fraction of its "
                        "profiles in each camera (a wholly visible sphere has ~1)"),
      params::Number<O>("partial_max_rms_px", &O::partial_max_rms_px, "px", Range::Above(0),
                        "each sphere of a partial pose: tangent-residual RMS at most max(this, "
                        "`partial_max_rms_frac` × image radius)"),
      params::Number<O>("partial_max_rms_frac", &O::partial_max_rms_frac, "px/px", Range::ClosedOpen(0, 1),
                        "the same limit relative to the sphere's image radius (the larger of the two "
                        "cameras'): a visible sphere's RMS grows with its size"),
      params::Number<O>("partial_pair_tol_m", &O::partial_pair_tol_m, "m", Range::Above(0),
                        "two-sphere pose: the refined centres' distance within this of the model's"),
      params::Number<O>("partial_max_tilt_deg", &O::partial_max_tilt_deg, "deg", Range::OpenClosed(0, 180),
                        "two-sphere pose: the measured pair axis's elevation (angle to the y_H–x_H plane) "
                        "within this of the model axis's on a level marker (roll = pitch = 0, which keeps "
                        "every elevation); a tilted pair is not trusted with the level prior (and two "
                        "scattered distractors rarely pass)"),
      params::Choice<O>("partial_roll", &O::partial_roll, {"level", "initial"},
                        "two-sphere pose, turn about the pair's axis: `level` (marker z_M closest to z_H, the "
                        "docking assumption roll = pitch = 0) or `initial` (closest to the GA's rotation). In "
                        "4-DoF mode the yaw-only fit of the two centres is used"),
      params::Flag<O>("partial_turn_from_missing", &O::partial_turn_from_missing,
                      "two-sphere pose: the turn about the pair's axis from the left-out sphere's visible "
                      "edges where it shows enough of its silhouette, instead of the prior alone "
                      "(docs/occlusion.md \"The turn from a partly visible sphere\")"),
      params::Number<O>("partial_turn_max_deg", &O::partial_turn_max_deg, "deg", Range::OpenClosed(0, 90),
                        "turns searched: ± this from the prior"),
      params::Integer<O>("partial_turn_min_edges", &O::partial_turn_min_edges, "points", Range::AtLeast(3),
                         "boundary pixels along, and sub-pixel edges on, the turned sphere's silhouette (each "
                         "camera summed)"),
      params::Number<O>("partial_turn_max_outside_fraction", &O::partial_turn_max_outside_fraction, "fraction",
                        Range::Closed(0, 1),
                        "edges farther than `huber_px` outside the turned silhouette: at most this fraction"),
  };
  return table;
}

}  // namespace stereodock::estimation
