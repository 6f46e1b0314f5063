# As dock-front-mismatch (the typical calibration and marker mismatch of docs/mismatch.md),
# with the damped sway law instead of the paper's on/off one (beyond the paper,
# docs/control.md), as dock-left-sway-pd: does it absorb the marker's yaw bias?
name: dock-front-mismatch-pd
description: docking from the front with the typical mismatch and the damped (pd) sway law
mode: dock
duration_s: 120
stop_after_docked_s: 5
seed: 1
start:
  position_m: [-0.15, 0.0, 0.42]
  yaw_deg: 0
estimator:
  generations: 9
  latency_ms: 33.3
controller:
  sway_law: pd
  kp_sway_v_per_m: 30.0
  kd_sway_v_s_per_m: 25.0
  sway_max_offset_v: 1.2
mismatch:
  calibration:
    focal_error_left_pct: 0.041
    focal_error_right_pct: -0.050
    principal_point_error_left_px: [0.27, -0.88]
    principal_point_error_right_px: [1.09, -0.68]
    baseline_error_m: 0.000387       # +0.242 % of 0.16 m
    rotation_error_deg: 0.082        # the right camera turned 0.082 deg outwards
  marker:
    sphere_center_error_m: 0.001
    sphere_radius_error_m: 0.0002
    sphere_hue_error_deg: 5
