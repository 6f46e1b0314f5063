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
  - kind: clean
  - kind: key_light
    severities: [0.6, 0.9]
  - kind: shadows
    severities: [0.9]
  - kind: motion_blur
    severities: [5, 9, 15]
  - kind: led
    severities: [8]
  - kind: noise
    severities: [16]
  - kind: salt_pepper
    severities: [0.1]
  - kind: bubbles
    severities: [60]
