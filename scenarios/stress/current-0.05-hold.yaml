# Beyond the paper: current-0.04-hold.yaml one step up, 0.05 m/s ± 0.01 m/s (40 s period),
# with the same approach hold (docs/control.md "Sway and yaw hold during the approach") and
# damped sway law. At this current the marker is still lost now and then in servoing; it
# docks 20/20 since the search can turn to face a marker that is turned one way and off to
# the other side while swaying towards it (docs/docking.md "Search under a current"; 19/20
# with the sway search alone, 17/20 with the yaw search). Next step up: not tried.
name: current-0.05-hold
description: "lateral current 0.05 m/s ± 0.01 m/s, approach hold and damped sway"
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
    velocity_mps: [0.0, 0.05, 0.0]
    variation: sinusoid
    amplitude_mps: [0.0, 0.01, 0.0]
    period_s: 40
