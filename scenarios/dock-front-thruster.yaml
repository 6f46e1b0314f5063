# Docking from the front; the port horizontal thruster stops responding at 6 s (while
# servoing). Surge and yaw can no longer be controlled together, so the alignment stops
# improving: the watchdog aborts the run (zero thrust) after no_progress_s (shortened here
# to 15 s). (A dead vertical or lateral thruster does not stop this vehicle in calm water:
# it is neutrally buoyant and starts level, and y is aligned before docking.)
name: dock-front-thruster
description: docking from the front; the port horizontal thruster fails
mode: dock
duration_s: 150
seed: 1
start:
  position_m: [-0.15, 0.0, 0.42]
  yaw_deg: 0
estimator:
  generations: 9
  latency_ms: 33.3
docking:
  no_progress_s: 15
faults:
  thruster_failures:
    - {time_s: 6, thruster: horizontal_left}
