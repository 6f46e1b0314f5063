# Renderer fidelity (issue 16 part 3, docs/robustness.md "Renderer fidelity"):
# `stereodock sweep sweeps/fidelity.yaml --out DIR`. What an independent renderer (POV-Ray;
# the independent validation set of docs/validation.md, here at ../shared/validation) showed the estimators and our default scene does not. Same header as
# sweeps/default.yaml. Severity units per kind (report/sweep_fidelity.h):
# key_light = share of the marker face's light from a key light up-left-front (0 = flat,
# ambient only); shadows / hard_shadows = the same share, with a grey backing plate behind the
# marker and the marker's soft (2° key light, 2 cm LEDs) / hard shadows on it; arm_grey =
# albedo of arms, hub, post (default 0.55); white_plate = albedo of a backing plate (default
# light, no shadows); pale_pool = tiles blended towards white (1 = white pool); sphere_px =
# sphere image radius in px (the marker at the distance that gives it, ±5 %); gamma = both
# cameras gamma-encoded (1 = linear as rendered); gamma_right = the right camera only;
# white_balance_right = the right camera w warmer (gains B, G, R = 1 - w, 1, 1 + w).
docs: [docs/robustness.md, docs/fitness.md, docs/rendering.md]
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
  - kind: key_light
    severities: [0, 0.6, 0.9]
  - kind: shadows
    severities: [0.3, 0.6, 0.9]
  - kind: hard_shadows
    severities: [0.6, 0.9]
  - kind: arm_grey
    severities: [0.2, 0.9]
  - kind: white_plate
    severities: [0.8, 0.95]
  - kind: pale_pool
    severities: [0.5, 1.0]
  - kind: sphere_px
    severities: [5, 9, 12, 20, 28, 35]
  - kind: gamma
    severities: [1.8, 2.2, 2.6]
  - kind: gamma_right
    severities: [1.8, 2.2]
  - kind: white_balance_right
    severities: [0.05, 0.1, 0.2]
