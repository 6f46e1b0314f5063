# Docking from the front with the marker hidden completely for 4 s while servoing (all
# three spheres occluded): the vehicle must coast with zero thrust, enter the safe state
# after 1 s, back off, and re-approach and dock once the marker is visible again.
name: dock-front-lost
description: docking from the front with the marker lost for 4 s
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
  occluders:
    - {start_s: 14, duration_s: 4, sphere: red, fraction: 1.0}
    - {start_s: 14, duration_s: 4, sphere: green, fraction: 1.0}
    - {start_s: 14, duration_s: 4, sphere: blue, fraction: 1.0}
