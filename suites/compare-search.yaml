# The default search (sway, yaw, or face-and-sway by the marker's last yaw and bearing,
# docs/docking.md "Search under a current") against the search that always yaws
# (docking.search_sway_offset_v: 0, the behaviour before the sway search), under a lateral
# current, where the marker leaves the view because the vehicle drifts:
#   current-0.04-off      0.04 ± 0.01 m/s, the paper's approach and on/off sway
#   current-0.04-pd       0.04 ± 0.01 m/s, the paper's approach and the pd sway law
#   current-0.05-hold-pd  0.05 ± 0.01 m/s, the approach hold and the pd sway law
# (scenarios/stress/current-0.03.yaml with the velocity overridden). Was
# scripts/compare-search.sh (docs/suites.md).
name: compare-search
title: "The search under a lateral current: default against yaw only"
docs: [docs/docking.md]
seeds: 20
scenarios:
  - {name: current-0.04-off, file: stress/current-0.03, set: ["disturbances.current.velocity_mps=[0.0, 0.04, 0.0]"]}
  - {name: current-0.04-pd, file: stress/current-0.03,
     set: ["disturbances.current.velocity_mps=[0.0, 0.04, 0.0]", controller.sway_law=pd]}
  - {name: current-0.05-hold-pd, file: stress/current-0.03,
     set: ["disturbances.current.velocity_mps=[0.0, 0.05, 0.0]", controller.sway_law=pd, docking.approach_hold=true,
           docking.approach_hold_fitness=0.2]}
variants:
  - {name: default}
  - {name: yaw, set: [docking.search_sway_offset_v=0]}
columns:
  - docked
  - {metric: time_to_dock_s, stats: [median, max]}
  - {metric: docking_attempts, stats: [median, max], runs: docked}
  - {metric: events, text: "swaying towards it", name: searches_swayed, title: "searches swayed"}
  - {metric: events, text: "searching towards", name: searches_yawed, title: "searches yawed"}
  - {metric: events, text: "to face it", name: searches_faced, title: "searches faced and swayed"}
  - {metric: events, text: "search -> servoing", name: searches_found, title: "searches that found the marker"}
  - {metric: outcome_is, text: aborted, title: aborted}
  - thrust_on_stale_pose
