# Docking from in front of the marker (paper §6.5, Fig. 23a, Figs. 24-25, 28).
# The vehicle starts 1.40 m from the marker, level with it, heading straight at it; it
# approaches slowly until the marker is detected (x <= 1.0 m is inside the GA's search
# range), servos to x = 0.600 m and docks to x = 0.350 m. Frames: docs/frames.md; pool
# frame W: origin at the centre of the water surface, x towards the station wall, z down.
name: dock-front
description: docking from a start in front of the marker (paper Fig. 23a)
mode: dock
duration_s: 120
stop_after_docked_s: 5
seed: 1
start:
  position_m: [-0.15, 0.0, 0.42]   # camera frame H in W; the marker is at (1.25, 0, 0.35)
  yaw_deg: 0
estimator:
  generations: 9                   # the paper's 9 generations per 33 ms frame
  latency_ms: 33.3
