# Docking from the front with three coloured balls fixed beside the marker, one of each
# sphere's colour and size (radius 20 mm, the marker spheres' look), 0.20-0.25 m from its
# centre in the marker's plane: in view from the approach to the docked pose. Each passes the
# same hue mask as the sphere it imitates (docs/scenarios.md "distractors").
name: dock-front-distractors
description: docking from the front with a red, a green and a blue ball beside the marker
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
  distractors:
    - {start_s: 0, duration_s: 150, position_m: [1.25, 0.22, 0.30], radius_m: 0.02, colour: red}
    - {start_s: 0, duration_s: 150, position_m: [1.25, -0.24, 0.36], radius_m: 0.02, colour: green}
    - {start_s: 0, duration_s: 150, position_m: [1.25, 0.05, 0.15], radius_m: 0.02, colour: blue}
