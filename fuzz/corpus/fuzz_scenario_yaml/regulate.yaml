# Regulation at the servoing pose without disturbance (paper §6.3, Fig. 17): the vehicle
# starts 0.60 m from the marker and keeps x = 0.600, y = 0, z = -0.067 m, yaw 0.
name: regulate
description: regulating at the servoing pose without disturbance (paper Fig. 17)
mode: regulate
duration_s: 60
seed: 1
start:
  position_m: [0.63, 0.02, 0.43]
  yaw_deg: 2
estimator:
  generations: 9
  latency_ms: 33.3
