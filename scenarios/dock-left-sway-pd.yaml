# dock-left (paper Fig. 23b) with the damped sway law instead of the paper's on/off one
# (beyond the paper, docs/control.md "Sway with damping"): compare with dock-left.yaml.
name: dock-left-sway-pd
description: docking from the left start with the PD sway law (beyond the paper)
mode: dock
duration_s: 120
stop_after_docked_s: 5
seed: 1
start:
  position_m: [-0.10, -0.35, 0.42]
  yaw_deg: 12
estimator:
  generations: 9
  latency_ms: 33.3
controller:
  sway_law: pd
  kp_sway_v_per_m: 30.0
  kd_sway_v_s_per_m: 25.0
  sway_max_offset_v: 1.2
