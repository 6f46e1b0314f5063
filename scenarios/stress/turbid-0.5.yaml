# Stress suite (issue 4, docs/stress.md, `stereodock report --suite stress`): dock-front with
# turbid water, turbidity 0.5 for the whole run; 0.55 did not dock (2 of 2 seeds timed out).
name: turbid-0.5
description: "turbidity 0.5 (attenuation and backscatter)"
mode: dock
duration_s: 150
seed: 1
start:
  position_m: [-0.15, 0.0, 0.42]
  yaw_deg: 0
image:
  turbidity: 0.5
estimator:
  generations: 9
  latency_ms: 33.3
