# Docking from the front (as dock-front) with the estimator's models off the truth as a real
# checkerboard calibration and a built marker are (docs/mismatch.md "A typical calibration").
# The renderer keeps the true default rig and marker; the estimator gets these errors.
# Calibration: one typical error of a real stereo calibration with its correlations, from
# OpenCV's own stereo photographs (13 pairs, RMS 0.215 px): the leave-one-out calibration of
# median depth error, its deviations from the full calibration x sqrt(12), principal points
# at f = 400 px (tests/vision/calibration_uncertainty_test.cc prints them; it also prints the
# jackknife sigmas: focal 0.13-0.14 %, cx 1.3-1.5 px at f = 535 px, baseline 0.14 %, toe
# 0.09 deg, depth 0.11-0.12 %). Its tilt (+0.017 deg) and roll (-0.020 deg) between the
# cameras are not represented (the mismatch turns the right camera about its vertical only).
# Marker: every sphere centre 1 mm off in a direction drawn from the run's seed, the balls
# 0.2 mm larger in radius, their paint 5 deg of hue off the model.
name: dock-front-mismatch
description: docking from the front with a typical calibration and marker-build mismatch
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
