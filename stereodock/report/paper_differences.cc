// Our additions to the paper, with their state in a scenario.
#include "stereodock/report/paper_differences.h"

#include "stereodock/report/number_format.h"

namespace stereodock::report {

std::vector<Addition> AdditionsToThePaper(const sim::Scenario& s) {
  const auto& e = s.estimator.options;
  const bool rmga = s.estimator.kind == estimation::EstimatorKind::kRmga;
  const bool refine = rmga && e.refine_enabled;
  const auto& d = s.docking;
  const auto& c = s.controller;
  std::vector<Addition> v;
  v.push_back({"estimation", "refinement after the GA (sub-pixel silhouette edges, tangent-cone fit per sphere, "
               "rigid fit of the centres)", refine, "none: the GA's best is the pose",
               "docs/fitness.md §4"});
  v.push_back({"estimation", "colour edges (each mask edge moved to the half-way point of the colour profile across it)",
               refine && e.refine.colour_edges, "none (no refinement)", "docs/fitness.md §4, step 2a"});
  v.push_back({"estimation", "partial pose: with one sphere hidden or misfitting, the pose from the other two "
               "(turned by the hidden one's visible outline where it shows)", refine && e.refine.partial_pose,
               "the GA's pose on whatever the spheres show", "docs/occlusion.md"});
  v.push_back({"estimation", "a pose the refinement could not confirm is detected only at F ≥ 0.85",
               refine && e.unconfirmed_detection_threshold > e.detection_threshold, "F ≥ 0.5 for every pose",
               "docs/parameters.md (unconfirmed_detection_threshold)"});
  v.push_back({"estimation", "motion prediction (the pose extrapolated from the last two detections joins the population)",
               rmga && e.prediction.enabled, "none: the population is carried over as it is", "docs/fitness.md §3a"});
  v.push_back({"estimation", "a best pose at the search box's edge is not a detection", rmga && e.boundary_margin_fraction > 0,
               "F ≥ 0.5 anywhere in the box", "docs/parameters.md (boundary_margin_fraction)"});
  v.push_back({"colour masks", "masks adapted to the water every frame (white balance, chroma and value gates)",
               e.mask.adaptive, "fixed hue windows in HSV (the marker file's fixed saturation and value gates, docs/files.md)", "docs/colour.md"});
  v.push_back({"colour masks", "grey-surface rule (a grey area larger than a sphere keeps the grey-hue windows strict)",
               e.mask.adaptive && e.mask.grey_surface_area_fraction < 1.0, "none (fixed masks)",
               "docs/colour.md, \"Grey surfaces in clear water\""});
  v.push_back({"frames", "frame guard: dropped, frozen, black and stale frames are not estimated", true,
               "not described", "docs/faults.md"});
  v.push_back({"control", "no thrust from a pose older than one frame (50 ms) or a missing one", true, "not described",
               "docs/control.md, \"Safe state\""});
  v.push_back({"control", "sway on-level 2.5 ± " + FixedOrEmpty(c.sway_on_offset_v, 1) +
               " V instead of full thrust", c.sway_on_offset_v < 2.5, "0 V / 5 V (eq. 2)", "docs/control.md"});
  v.push_back({"control", "damped sway law (pd)", c.sway_law == control::SwayLaw::kPd, "on/off (eq. 2)",
               "docs/control.md, \"Sway with damping\""});
  v.push_back({"control", "dead-band compensation per thruster after mixing", c.dead_band_v > 0,
               "compensated per axis (Fig. 15)", "docs/control.md, \"Dead-band compensation\""});
  v.push_back({"docking", "sway and yaw hold during the approach", d.approach_hold,
               "constant forward thrust, no steering", "docs/control.md, \"Sway and yaw hold\""});
  v.push_back({"docking", "leave the approach after " + std::to_string(d.detect_frames) + " consecutive detections",
               d.detect_frames > 1, "the first F ≥ 0.5", "docs/docking.md"});
  v.push_back({"docking", "docking starts only with |e_x| ≤ " + std::to_string(static_cast<int>(1000 * d.start_x_tolerance_m + 0.5)) +
               " mm too", true, "|e_y|, |e_z| only", "docs/docking.md"});
  v.push_back({"docking", "after a suspended docking x_d climbs back to 0.600 m at the docking rate", true,
               "back to visual servoing (how x_d returns is not described)", "docs/docking.md"});
  v.push_back({"docking", "marker lost for " + FixedOrEmpty(d.lost_timeout_s, 1) +
               " s: safe state, back off, re-approach", true, "none", "docs/docking.md"});
  v.push_back({"docking", "search for a marker that left the view (sway, yaw or face-and-sway)", d.search_s > 0,
               "none", "docs/docking.md"});
  v.push_back({"docking", "approach without a detection for " + std::to_string(static_cast<int>(d.approach_timeout_s)) +
               " s aborts", d.approach_timeout_s > 0, "no limit", "docs/docking.md"});
  v.push_back({"docking", "watchdog: no progress for " + std::to_string(static_cast<int>(d.no_progress_s)) + " s or more than " +
               std::to_string(d.max_docking_attempts) + " docking attempts aborts",
               s.mode == sim::RunMode::kDock, "none", "docs/docking.md, docs/faults.md"});
  return v;
}

}  // namespace stereodock::report
