# The approach of issue 16 through the independent validation set's rig: run it with
# `--calib ../shared/validation/calib.yaml` (distorted, k1 ~ -0.15, the right camera toed in
# by 0.8 deg and rolled by -0.2 deg) and `--record DIR`, and replay the recording with
# `stereodock run` (scripts/replay-approach.sh, docs/validation.md "An approach through the
# validation rig"). The marker starts 0.9 m ahead, 60 mm to the side and turned 6 deg, well
# inside the estimator's search box, so that it is in view from the first frame; the vehicle
# servos and docks (~0.3 m at the end). Our renderer's default pool scene: what differs from
# dock-front is the rig (its lens, toe-in and roll), which renderer and estimator share here.
name: approach-validation-rig
description: "approach from 0.9 m through the validation set's rig, recorded for stereodock run"
mode: dock
duration_s: 22
stop_after_docked_s: 1
seed: 1
start:
  position_m: [0.35, -0.06, 0.42]
  yaw_deg: 6
estimator:
  generations: 9
  latency_ms: 33.3
