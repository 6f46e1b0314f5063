# Stress suite (issue 4, docs/stress.md, `stereodock report --suite stress`): dock-front with
# turbid water, turbidity 1.0 for the whole run, the most the scenario reader allows (35 % of the light at
# the servoing distance; code 796db7d: docked 2 of 2 seeds). Before the adaptive colour masks the limit was 0.5.
name: turbid-1.0
description: "turbidity 1.0 (attenuation and backscatter)"
mode: dock
duration_s: 150
seed: 1
start:
  position_m: [-0.15, 0.0, 0.42]
  yaw_deg: 0
image:
  turbidity: 1.0
estimator:
  generations: 9
  latency_ms: 33.3
