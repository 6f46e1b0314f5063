# Docking from the front; the right camera is disconnected for 3 s at 8 s (while docking):
# no stereo pair, so no pose; the vehicle coasts, goes safe after 1 s, and resumes when the
# camera comes back.
name: dock-front-disconnect
description: docking from the front with the right camera disconnected for 3 s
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
    disconnects:
      - {start_s: 8, duration_s: 3, camera: right}
