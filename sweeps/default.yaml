# Robustness sweep of both estimators (`stereodock sweep sweeps/default.yaml --out DIR`).
# Severity units per kind (docs/robustness.md): bubbles = bubbles per frame in front of the
# marker; occlusion = hidden fraction of `sphere` (0..1); turbidity = τ (0..1); light = global
# light gain; led = LED power × default (0 = off); noise = σ in DN; salt_pepper = fraction of
# pixels; distractors = coloured spheres (red, green, blue, red, ...); motion_blur = kernel px;
# no_marker_away / no_marker_far = distractor count in frames without a marker in range.
docs: [docs/robustness.md, docs/colour.md]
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
  - kind: bubbles
    severities: [20, 60, 150]
  - kind: occlusion
    sphere: red
    severities: [0.3, 0.5, 0.7, 1.0]
  - kind: occlusion
    sphere: green
    severities: [0.3, 0.5, 0.7, 1.0]
  - kind: occlusion
    sphere: blue
    severities: [0.3, 0.5, 0.7, 1.0]
  - kind: occlusion
    sphere: all
    severities: [1.0]
  - kind: turbidity
    severities: [0.25, 0.5, 0.75, 1.0]
  - kind: light
    severities: [0.2, 0.4, 2.0]
  - kind: led
    severities: [0, 3, 8]
  - kind: noise
    severities: [4, 8, 16]
  - kind: salt_pepper
    severities: [0.01, 0.03, 0.1]
  - kind: distractors
    severities: [1, 3, 6]
  - kind: motion_blur
    severities: [5, 9, 15]
  - kind: no_marker_away
    severities: [0, 3]
  - kind: no_marker_far
    severities: [0, 3]
