seed: 1
poses: 100
frames: 10
generations: 30
marker_distance_m: [0.4, 0.9]
yaw_abs_deg: 10
roll_pitch_abs_deg: 2
false_lock_mm: 20
estimators: [rmga]
disturbances:
  - kind: bubbles
    severities: [60]
  - kind: led
    severities: [8]
  - kind: key_light
    severities: [0.6]
