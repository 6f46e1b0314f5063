# Docking from the front with air bubbles rising in front of the cameras for 20 s
# (paper §2.5 and ref. [13]).
name: dock-front-bubbles
description: docking from the front through a curtain of air bubbles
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
  bubbles:
    - {start_s: 10, duration_s: 20, rate_per_s: 40, radius_min_m: 0.002, radius_max_m: 0.008}
