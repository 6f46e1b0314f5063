# Docking from the front; the left camera delivers black frames for 3 s at 8 s (lens
# covered, sensor dead): the frame guard rejects them, the vehicle coasts, goes safe, and
# resumes when the images come back.
name: dock-front-black
description: docking from the front with the left camera black for 3 s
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
    black:
      - {start_s: 8, duration_s: 3, camera: left}
