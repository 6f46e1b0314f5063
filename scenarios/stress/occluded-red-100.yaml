# Stress suite (issue 4, docs/stress.md, `stereodock report --suite stress`): dock-front with
# the red sphere wholly hidden (both cameras) from 5 s to the end: the partial two-sphere pose (docs/occlusion.md)
# docks (code 796db7d: 2 of 2 seeds). Hiding the green or the blue sphere instead timed out at 796db7d and docks
# since cb94423 (20/20 each, docs/robustness.md). Before the partial pose the limit was 70 % (90 % timed out).
name: occluded-red-100
description: "red sphere wholly hidden from 5 s to the end"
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
    - {start_s: 5, duration_s: 145, sphere: red, fraction: 1.0}
