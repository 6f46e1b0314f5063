# Regulation with two pushes along z of W (downwards), 175 mm within 1.75 s, at 20 s and
# 60 s (paper §6.4: 150-200 mm within 1.5-2.0 s; Figs. 18-21).
name: regulate-push-z
description: regulating with pushes along z (paper Fig. 19-21)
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
    - {time_s: 20, axis: z, displacement_m: 0.175, duration_s: 1.75}
    - {time_s: 60, axis: z, displacement_m: 0.175, duration_s: 1.75}
