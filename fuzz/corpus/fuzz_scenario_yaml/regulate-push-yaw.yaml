# Regulation with two yaw pushes of 15 deg within 1 s (15 deg/s), at 20 s and 60 s
# (paper §6.4, Fig. 22).
name: regulate-push-yaw
description: regulating with pushes about z (paper Fig. 22)
mode: regulate
duration_s: 90
seed: 1
start:
  position_m: [0.65, 0.0, 0.417]
  yaw_deg: 0
estimator:
  generations: 9
  latency_ms: 33.3
disturbances:
  pushes:
    - {time_s: 20, axis: yaw, yaw_deg: 15, duration_s: 1.0}
    - {time_s: 60, axis: yaw, yaw_deg: 15, duration_s: 1.0}
