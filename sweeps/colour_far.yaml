# Colour model in turbid water, far marker (docs/colour.md): sweeps/colour.yaml with the
# marker 0.7-0.9 m ahead, where tau = 1 leaves 25 % of the light (the renderer caps tau at 1).
docs: [docs/colour.md, docs/robustness.md]
seed: 1
poses: 100                   # N per cell
frames: 10                   # K frames per pose for the RM-GA, cold start
generations: 30              # RM-GA generations per frame
marker_distance_m: [0.7, 0.9]     # far poses: 25 % of the light at τ = 1 (docs/colour.md)
yaw_abs_deg: 10
roll_pitch_abs_deg: 2
false_lock_mm: 20
estimators: [rmga, blob]
disturbances:
  - kind: turbidity
    severities: [0.75, 1.0]
