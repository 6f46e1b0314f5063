# Stress suite (issue 4, docs/stress.md, `stereodock report --suite stress`): dock-front with
# sensor noise sigma 32 DN (default 2) for the whole run; the most tried, it still docked.
name: noise-32
description: "Gaussian sensor noise, sigma 32 DN"
mode: dock
duration_s: 150
seed: 1
start:
  position_m: [-0.15, 0.0, 0.42]
  yaw_deg: 0
image:
  noise_sigma: 32
estimator:
  generations: 9
  latency_ms: 33.3
