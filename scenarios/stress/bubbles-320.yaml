# Stress suite (issue 4, docs/stress.md, `stereodock report --suite stress`): dock-front with
# air bubbles rising in front of the cameras for the whole run, 320 per second (8x dock-front-bubbles; the heaviest tried, it still docked: bubbles cost render time, not docking).
name: bubbles-320
description: "air bubbles, 320 per second from 5 s to the end"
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
    - {start_s: 5, duration_s: 145, rate_per_s: 320, radius_min_m: 0.002, radius_max_m: 0.008}
