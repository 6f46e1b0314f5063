# Stress suite (issue 4, docs/stress.md, `stereodock report --suite stress`): dock-front with
# air bubbles rising in front of the cameras from 5 s on, 640 per second (16x dock-front-bubbles; the heaviest tried,
# code 796db7d: docked 2 of 2 seeds, with 2 and 10 docking attempts). Before, 320 per second was the heaviest tried.
name: bubbles-640
description: "air bubbles, 640 per second from 5 s to the end"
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
    - {start_s: 5, duration_s: 145, rate_per_s: 640, radius_min_m: 0.002, radius_max_m: 0.008}
