# What the estimator's best pose scores when the marker is NOT in view, under the stress
# suite's disturbances: the approach hold (docking.approach_hold) steers sway on any fresh pose
# with F >= approach_hold_fitness (0.2), so an empty view must stay well below it (docs/control.md
# "Sway and yaw hold during the approach"). Each run is dock-front or a stress scenario with the
# vehicle turned away from the marker (yaw 180, 90, -90 deg: the end wall with its T target, the
# side walls), the hold on, 12 s, seeds 1-2. The last row puts three coloured balls (the sphere
# colours, 20 mm, 0.2-0.5 m apart, not in the marker's layout) 1.05 m ahead of the vehicle turned
# away: they reach F 0.32, and the hold's second test (docking.approach_hold_min_cover) is what
# keeps it from steering on them. Was scripts/check-hold-threshold.sh (docs/suites.md).
name: check-hold-threshold
title: "The approach hold's threshold against views without the marker"
docs: [docs/control.md, docs/robustness.md]
seeds: 2
scenarios:
  - dock-front
  - stress/bubbles-640
  - stress/noise-32
  - stress/turbid-1.0
  - stress/dim-0.075
  - name: distractors
    file: dock-front
    set:
      - "disturbances.distractors=[{start_s: 0, duration_s: 12, position_m: [-1.2, 0.22, 0.35], radius_m: 0.02, colour: red},
         {start_s: 0, duration_s: 12, position_m: [-1.2, -0.24, 0.45], radius_m: 0.02, colour: green},
         {start_s: 0, duration_s: 12, position_m: [-1.2, 0.05, 0.25], radius_m: 0.02, colour: blue}]"
variants:
  - {name: yaw180, set: [start.yaw_deg=180, duration_s=12, docking.approach_hold=true, docking.approach_hold_fitness=0.2]}
  - {name: yaw90, set: [start.yaw_deg=90, duration_s=12, docking.approach_hold=true, docking.approach_hold_fitness=0.2],
     scenarios: [dock-front, stress/bubbles-640, stress/noise-32, stress/turbid-1.0, stress/dim-0.075]}
  - {name: yaw-90, set: [start.yaw_deg=-90, duration_s=12, docking.approach_hold=true, docking.approach_hold_fitness=0.2],
     scenarios: [dock-front, stress/bubbles-640, stress/noise-32, stress/turbid-1.0, stress/dim-0.075]}
columns:
  - {metric: estimated, reduce: sum, stats: [sum], title: frames}
  - {metric: fitness, reduce: max, stats: [max], title: max F}
  - {metric: fitness, reduce: p99, stats: [max], title: "p99 F (the larger of the runs)"}
  - {metric: pose_used, reduce: sum, states: [approach], stats: [sum], title: periods the hold steered}
  - {metric: detected, reduce: sum, stats: [sum], title: detections}
