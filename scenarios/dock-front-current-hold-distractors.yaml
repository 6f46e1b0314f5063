# Beyond the paper: stress/current-0.04-hold.yaml (0.04 ± 0.01 m/s side current, approach
# hold, damped sway) with dock-front-distractors.yaml's three balls of the spheres' colours
# beside the marker. While the marker is beyond the search box the hold's cover test passes on
# it, so the hold steers on a pose that the balls might pull aside; measured 10/10 docked in
# 18.1-18.6 s, seeds 1-10 (docs/control.md "A second test for the hold").
name: dock-front-current-hold-distractors
description: "0.04 m/s side current with the approach hold, three coloured balls beside the marker"
mode: dock
duration_s: 150
seed: 1
start:
  position_m: [-0.15, 0.0, 0.42]
  yaw_deg: 0
estimator:
  generations: 9
  latency_ms: 33.3
controller:
  sway_law: pd
docking:
  approach_hold: true
  approach_hold_fitness: 0.2
disturbances:
  current:
    velocity_mps: [0.0, 0.04, 0.0]
    variation: sinusoid
    amplitude_mps: [0.0, 0.01, 0.0]
    period_s: 40
  distractors:
    - {start_s: 0, duration_s: 150, position_m: [1.25, 0.22, 0.30], radius_m: 0.02, colour: red}
    - {start_s: 0, duration_s: 150, position_m: [1.25, -0.24, 0.36], radius_m: 0.02, colour: green}
    - {start_s: 0, duration_s: 150, position_m: [1.25, 0.05, 0.15], radius_m: 0.02, colour: blue}
