# Docking from the front through lighting steps: the light falls to 50 % at 12 s and to
# 35 % at 20 s, then returns to 100 % at 30 s (paper §2.5, ref. [16]).
name: dock-front-lighting
description: docking from the front through lighting steps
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
  light_steps:
    - {time_s: 12, gain: 0.5}
    - {time_s: 20, gain: 0.35}
    - {time_s: 30, gain: 1.0}
