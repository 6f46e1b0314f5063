# The approach hold (docking.approach_hold, docs/control.md "Sway and yaw hold during the
# approach") under a lateral current of 0.04 and 0.05 m/s (± 0.01 m/s, 40 s period,
# scenarios/stress/current-0.03.yaml with the velocity overridden, 150 s) and on the three paper
# starts. Configurations: off (the paper's approach, on/off sway), pd (the damped sway law alone),
# hold (the hold alone), hold-pd (both). Seeds as docs/control.md measured them
# (`scripts/compare-approach-hold.sh 20 out 5`): 20 for the currents, 10 for the parts alone,
# 5 for the paper starts; --seeds N caps them all. Was scripts/compare-approach-hold.sh
# (docs/suites.md; its last line, the statistics of the approach's sub-detection poses pooled
# over frames, is not a suite column).
name: compare-approach-hold
title: "The approach hold under a lateral current and on the paper's starts"
docs: [docs/control.md]
seeds: 20
scenarios:
  - {name: current-0.04, file: stress/current-0.03, set: ["disturbances.current.velocity_mps=[0.0, 0.04, 0.0]"]}
  - {name: current-0.05, file: stress/current-0.03, set: ["disturbances.current.velocity_mps=[0.0, 0.05, 0.0]"]}
  - {name: dock-front, file: dock-front, seeds: 5}
  - {name: dock-left, file: dock-left, seeds: 5}
  - {name: dock-right, file: dock-right, seeds: 5}
variants:
  - {name: "off", scenarios: [current-0.04, current-0.05]}
  - {name: pd, set: [controller.sway_law=pd], scenarios: [current-0.04], seeds: 10}
  - {name: hold, set: [docking.approach_hold=true, docking.approach_hold_fitness=0.2],
     scenarios: [current-0.04, dock-front, dock-left, dock-right], seeds: 10}
  - {name: hold-pd, set: [controller.sway_law=pd, docking.approach_hold=true, docking.approach_hold_fitness=0.2]}
columns:
  - docked
  - {metric: time_to_dock_s, stats: [median, max]}
  - {metric: docking_attempts, stats: [median, max]}
  - {metric: marker_abs_y_at_servoing_mm, stats: [median, max], title: "|y| of the marker at servoing's start, median / max [mm]"}
  - thrust_on_stale_pose
  - {metric: first_event_s, text: " hold: ", name: hold_start_s, stats: [median, min, max],
     title: "hold start, median / min / max [s]"}
  - {metric: vehicle_y_at_servoing_mm, stats: [median, max], title: "vehicle's sideways offset in W at servoing's start, median / max [mm]"}
  - {metric: vehicle_vy_at_servoing_mmps, stats: [median, max], title: "its sideways speed then, median / max [mm/s]"}
