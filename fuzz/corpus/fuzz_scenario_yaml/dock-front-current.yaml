# Docking from the front against a slowly varying cross current (beyond the paper):
# 20 mm/s to starboard on average, ±10 mm/s over a 40 s period.
name: dock-front-current
description: docking from the front in a cross current
mode: dock
duration_s: 150
seed: 1
start:
  position_m: [-0.15, 0.0, 0.42]
  yaw_deg: 0
estimator:
  generations: 9
  latency_ms: 33.3
disturbances:
  current:
    velocity_mps: [0.0, 0.02, 0.0]
    variation: sinusoid
    amplitude_mps: [0.0, 0.01, 0.0]
    period_s: 40
