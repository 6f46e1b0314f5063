# Docking from the front; for 2 s at 8 s the estimator's output is NaN (a numerical fault
# upstream): the state machine must never use it, the vehicle coasts, goes safe after 1 s,
# and resumes.
name: dock-front-nan
description: docking from the front with NaN estimator output for 2 s
mode: dock
duration_s: 150
seed: 1
start:
  position_m: [-0.15, 0.0, 0.42]
  yaw_deg: 0
estimator:
  generations: 9
  latency_ms: 33.3
faults:
  nan_pose:
    - {start_s: 8, duration_s: 2}
