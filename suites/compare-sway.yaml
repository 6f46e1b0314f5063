# The paper's on/off sway law against the damped one (controller.sway_law: pd, docs/control.md
# "Sway with damping") on the three paper starts and a 40 s regulation. Was
# scripts/compare-sway.sh (docs/suites.md). Run: stereodock report --suite suites/compare-sway.yaml
name: compare-sway
title: "On/off against damped sway: the paper's starts and a 40 s regulation"
docs: [docs/control.md]
seeds: 10
scenarios:
  - dock-front
  - dock-left
  - dock-right
  - {name: regulate, file: regulate, set: [duration_s=40]}
variants:
  - {name: on_off, set: [controller.sway_law=on_off]}
  - {name: pd, set: [controller.sway_law=pd]}
columns:
  - docked
  - {metric: time_to_dock_s, stats: [median, max]}
  - {metric: docking_attempts, stats: [median, max]}
  - {metric: true_e_y_mm, reduce: rms, from_s: 10, states: [servoing, docking, docked], stats: [median],
     title: "RMS |e_y| after 10 s, median [mm]"}
  - {metric: true_e_y_mm, reduce: max_abs, from_s: 10, states: [servoing, docking, docked], stats: [max],
     title: "max |e_y| after 10 s [mm]"}
