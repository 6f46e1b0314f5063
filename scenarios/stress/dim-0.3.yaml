# Stress suite (issue 4, docs/stress.md, `stereodock report --suite stress`): dock-front with
# the light dimmed to 30 % for the whole run; 25 % did not dock (timed out).
name: dim-0.3
description: "global light at 30 %"
mode: dock
duration_s: 150
seed: 1
start:
  position_m: [-0.15, 0.0, 0.42]
  yaw_deg: 0
image:
  light_gain: 0.3
estimator:
  generations: 9
  latency_ms: 33.3
