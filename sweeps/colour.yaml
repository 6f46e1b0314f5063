# Colour model in turbid water (issue 4 part 5, docs/colour.md):
# `stereodock sweep sweeps/colour.yaml --out DIR`. Same header as sweeps/default.yaml;
# the turbidity cells the adaptive masks are for, plus the cells that must not get worse
# (clean, light level, distractors in the marker's colours, frames without the marker).
docs: [docs/colour.md]
seed: 1
poses: 100                   # N per cell
frames: 10                   # K frames per pose for the RM-GA, cold start
generations: 30              # RM-GA generations per frame
marker_distance_m: [0.4, 0.9]
yaw_abs_deg: 10
roll_pitch_abs_deg: 2
false_lock_mm: 20
estimators: [rmga, blob]
disturbances:
  - kind: clean
  - kind: turbidity
    severities: [0.5, 0.75, 1.0]
  - kind: light
    severities: [0.2, 0.4]
  - kind: distractors
    severities: [3, 6]
  - kind: no_marker_away
    severities: [0, 3]
  - kind: no_marker_far
    severities: [0, 3]
