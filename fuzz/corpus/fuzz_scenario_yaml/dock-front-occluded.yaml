# Docking from the front with half of the red sphere hidden for 10 s while servoing
# (paper §4.1 and ref. [14]: one partly occluded sphere).
name: dock-front-occluded
description: docking from the front with one sphere half occluded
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
  occluders:
    - {start_s: 12, duration_s: 10, sphere: red, fraction: 0.5}
