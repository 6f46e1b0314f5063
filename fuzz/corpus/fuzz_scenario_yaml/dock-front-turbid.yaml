# Docking from the front in turbid water (turbidity 0.4 of the renderer's scale).
name: dock-front-turbid
description: docking from the front in turbid water
mode: dock
duration_s: 150
seed: 1
start:
  position_m: [-0.15, 0.0, 0.42]
  yaw_deg: 0
image:
  turbidity: 0.4
estimator:
  generations: 9
  latency_ms: 33.3
