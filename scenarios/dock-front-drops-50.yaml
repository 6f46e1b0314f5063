# Docking from the front with half of the camera frames dropped at random (issue 4 fault
# list): every dropped period is a zero-thrust period; the vehicle must still dock.
name: dock-front-drops-50
description: docking from the front with 50 % of the frames dropped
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
  camera:
    drop_probability: 0.5
