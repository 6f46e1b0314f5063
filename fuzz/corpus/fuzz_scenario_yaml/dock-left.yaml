# Docking from the left side of the pool (paper Fig. 23b, Figs. 26, 29): the vehicle starts
# 0.35 m to port of the marker's line, heading 12 deg towards it.
name: dock-left
description: docking from a start on the left side of the pool (paper Fig. 23b)
mode: dock
duration_s: 120
stop_after_docked_s: 5
seed: 1
start:
  position_m: [-0.10, -0.35, 0.42]
  yaw_deg: 12
estimator:
  generations: 9
  latency_ms: 33.3
