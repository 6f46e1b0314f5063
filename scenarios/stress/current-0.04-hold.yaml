# Beyond the paper (docs/control.md "Sway and yaw hold during the approach"): dock-front with
# a lateral water current of 0.04 m/s ± 0.01 m/s (40 s period), one step above
# current-0.03.yaml, which does not dock as the paper's approach (no sway thrust, docs/docking.md):
# the current carries the vehicle ~0.24 m sideways before the first detection and the
# marker leaves the view in servoing. Here the approach hold steers sway and yaw from every
# fresh pose with F >= 0.2 while the approach's forward thrust continues, and the damped
# sway law (controller.sway_law: pd) keeps the on/off law's limit cycle under the side force
# from suspending docking again and again.
name: current-0.04-hold
description: "lateral current 0.04 m/s ± 0.01 m/s, approach hold and damped sway"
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
