# Docking from the front with 10 % of the camera frames dropped at random and a 1 s burst
# of drops at 8 s; the left camera freezes for 2 s at 12 s (both while servoing or docking).
name: dock-front-drops
description: docking from the front with dropped frames and a frozen camera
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
    drop_probability: 0.1
    drop_bursts:
      - {start_s: 8, duration_s: 1}
    freezes:
      - {start_s: 12, duration_s: 2, camera: left}
