# Stress suite (issue 4, docs/stress.md, `stereodock report --suite stress`): dock-front with
# a lateral water current of 0.03 m/s ± 0.01 m/s (40 s period); 0.04 m/s did not dock (code 796db7d, seed 1),
# with either sway law: during the approach (no sway thrust, docs/docking.md) the current carries the vehicle ~0.2 m
# sideways, the marker leaves the view right after the first detection, and search and re-approach repeat.
# With the approach hold (beyond the paper, opt-in) 0.04 m/s docks: current-0.04-hold.yaml.
name: current-0.03
description: "lateral current 0.03 m/s ± 0.01 m/s"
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
  current:
    velocity_mps: [0.0, 0.03, 0.0]
    variation: sinusoid
    amplitude_mps: [0.0, 0.01, 0.0]
    period_s: 40
