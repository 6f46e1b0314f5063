# Docking from the front; at 7 s a yaw push of 60 deg in 2 s turns the marker out of both
# cameras' view (half field of view ~39 deg). The marker is lost near the image edge, so
# after the safe hold the vehicle searches by yawing towards the side it left, finds it,
# and docks.
name: dock-front-fov
description: docking from the front; a yaw push turns the marker out of view
mode: dock
duration_s: 150
seed: 1
start:
  position_m: [-0.15, 0.0, 0.42]
  yaw_deg: 0
estimator:
  generations: 9
  latency_ms: 33.3
disturbances:
  pushes:
    - {time_s: 7, axis: yaw, yaw_deg: 60, duration_s: 2.0}
