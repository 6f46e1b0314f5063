# Docking from the right side of the pool (paper Fig. 23c, Figs. 27, 30): mirror of
# dock-left.
name: dock-right
description: docking from a start on the right side of the pool (paper Fig. 23c)
mode: dock
duration_s: 120
stop_after_docked_s: 5
seed: 1
start:
  position_m: [-0.10, 0.35, 0.42]
  yaw_deg: -12
estimator:
  generations: 9
  latency_ms: 33.3
