# Stress suite (issue 4, docs/stress.md, `stereodock report --suite stress`): dock-front with
# the red sphere 70 % hidden (mean of both cameras) from 5 s to the end; 90 % did not dock (2 of 2 seeds timed out).
name: occluded-red-70
description: "red sphere 70 % hidden from 5 s to the end"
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
    - {start_s: 5, duration_s: 145, sphere: red, fraction: 0.7}
