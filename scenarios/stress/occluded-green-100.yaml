# Stress suite (issue 4, docs/stress.md, `stereodock report --suite stress`): dock-front with
# the green sphere wholly hidden (both cameras) from 5 s to the end: the partial two-sphere pose from the red
# sphere and the blue one. Timed out at 796db7d (18 docking attempts); docks since cb94423, whose
# partial-pose RMS limit grows with the sphere's image radius (docs/occlusion.md, docs/robustness.md).
name: occluded-green-100
description: "green sphere wholly hidden from 5 s to the end"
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
    - {start_s: 5, duration_s: 145, sphere: green, fraction: 1.0}
