# Occlusion sweep of the RM-GA (issue 4, docs/occlusion.md):
# `stereodock sweep sweeps/occlusion.yaml --out DIR`. Header as sweeps/default.yaml.
# Severity units per kind (docs/robustness.md): occlusion = hidden fraction of `sphere`
# (0..1); distractors = coloured spheres (red, green, blue, red, ...); bubbles = bubbles per
# frame; no_marker_away / no_marker_far = distractor count in frames without a marker in
# range.
docs: [docs/occlusion.md]
seed: 1
poses: 100                   # N per cell
frames: 10                   # K frames per pose for the RM-GA, cold start
generations: 30              # RM-GA generations per frame
marker_distance_m: [0.4, 0.9]
yaw_abs_deg: 10
roll_pitch_abs_deg: 2
false_lock_mm: 20
estimators: [rmga]
disturbances:
  - kind: clean
  - kind: occlusion
    sphere: red
    severities: [0.5, 0.7, 0.9, 1.0]
  - kind: occlusion
    sphere: green
    severities: [0.5, 0.7, 0.9, 1.0]
  - kind: occlusion
    sphere: blue
    severities: [0.5, 0.7, 0.9, 1.0]
  - kind: distractors
    severities: [3, 6]
  - kind: no_marker_away
    severities: [0, 3]
  - kind: no_marker_far
    severities: [0, 3]
  - kind: bubbles
    severities: [60]
