# As dock-front-mismatch (the typical calibration and marker mismatch of docs/mismatch.md),
# with the blob + triangulation baseline estimator, as dock-front-blob. See dock-front-mismatch.yaml
# for where the figures come from.
name: dock-front-blob-mismatch
description: the blob baseline docking from the front with a typical calibration and marker-build mismatch
mode: dock
duration_s: 120
stop_after_docked_s: 5
seed: 1
start:
  position_m: [-0.15, 0.0, 0.42]
  yaw_deg: 0
estimator:
  kind: blob
  latency_ms: 33.3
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
