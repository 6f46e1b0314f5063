# Robustness sweep of both estimators (`stereodock sweep sweeps/default.yaml --out DIR`).
# Severity units per kind (docs/robustness.md): bubbles = bubbles per frame in front of the
# marker; occlusion = hidden fraction of `sphere` (0..1); turbidity = τ (0..1); light = global
# light gain; led = LED power × default (0 = off); noise = σ in DN; salt_pepper = fraction of
# pixels; distractors = coloured spheres (red, green, blue, red, ...); motion_blur = kernel px;
# no_marker_away / no_marker_far = distractor count in frames without a marker in range.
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
  - kind: bubbles
    severities: [150]
  - kind: occlusion
    sphere: green
    severities: [0.7]
  - kind: noise
    severities: [16]
  - kind: motion_blur
    severities: [5]
