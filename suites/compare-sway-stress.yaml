# The paper's on/off sway law against the damped one (controller.sway_law: pd, docs/control.md
# "Sway with damping") on the stress suite's two slowest scenarios (scenarios/stress/). Was
# scripts/compare-sway-stress.sh (docs/suites.md). Other stress scenarios: add them below.
name: compare-sway-stress
title: "On/off against damped sway under stress"
docs: [docs/control.md, docs/robustness.md]
seeds: 20
scenarios:
  - stress/bubbles-640
  - stress/current-0.03
variants:
  - {name: on_off, set: [controller.sway_law=on_off]}
  - {name: pd, set: [controller.sway_law=pd]}
columns:
  - docked
  - {metric: time_to_dock_s, stats: [median, max]}
  - {metric: docking_attempts, stats: [median, max], runs: docked}
  - {metric: lost_marker_s, stats: [median, max]}
  - {metric: rms_e_y_docking_mm, stats: [median], runs: docked, title: "RMS e_y while docking, median over docked runs [mm]"}
  - thrust_on_stale_pose
