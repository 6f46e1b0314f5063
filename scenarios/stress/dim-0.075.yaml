# Stress suite (issue 4, docs/stress.md, `stereodock report --suite stress`): dock-front with
# the light dimmed to 7.5 % for the whole run (code 796db7d: docked 2 of 2 seeds); 5 % did not dock (seed 1 timed out).
# Before the adaptive colour masks the limit was 30 % (25 % timed out).
name: dim-0.075
description: "global light at 7.5 %"
mode: dock
duration_s: 150
seed: 1
start:
  position_m: [-0.15, 0.0, 0.42]
  yaw_deg: 0
image:
  light_gain: 0.075
estimator:
  generations: 9
  latency_ms: 33.3
