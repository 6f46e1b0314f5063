# Stress suite (issue 4, docs/stress.md, `stereodock report --suite stress`): dock-front with
# sensor noise sigma 32 DN (default 2) for the whole run; 36 and 40 DN did not dock (code 796db7d, 36: 2 of 2
# seeds timed out; 40 is the renderer's limit).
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
