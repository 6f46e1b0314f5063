# Yaw pushes of growing size while regulating: scenarios/regulate-push-yaw-30.yaml with its one
# push at 20 s scaled to each size (all over 1 s, so the size in degrees is also the rate in
# deg/s), 30 s, seed 1 (docs/docking.md "Why a marker lost mid-view while the vehicle turns is
# searched too"). Was scripts/compare-yaw-push.sh (docs/suites.md).
name: compare-yaw-push
title: "Yaw pushes of growing size while regulating"
docs: [docs/docking.md, docs/fitness.md]
seeds: 1
scenarios:
  - {name: push-yaw, file: regulate-push-yaw-30, set: [duration_s=30]}
variants:
  - {name: 15deg, set: ["disturbances.pushes=[{time_s: 20, axis: yaw, yaw_deg: 15, duration_s: 1.0}]"]}
  - {name: 18deg, set: ["disturbances.pushes=[{time_s: 20, axis: yaw, yaw_deg: 18, duration_s: 1.0}]"]}
  - {name: 20deg, set: ["disturbances.pushes=[{time_s: 20, axis: yaw, yaw_deg: 20, duration_s: 1.0}]"]}
  - {name: 22deg, set: ["disturbances.pushes=[{time_s: 20, axis: yaw, yaw_deg: 22, duration_s: 1.0}]"]}
  - {name: 25deg, set: ["disturbances.pushes=[{time_s: 20, axis: yaw, yaw_deg: 25, duration_s: 1.0}]"]}
  - {name: 30deg, set: ["disturbances.pushes=[{time_s: 20, axis: yaw, yaw_deg: 30, duration_s: 1.0}]"]}
  - {name: 40deg, set: ["disturbances.pushes=[{time_s: 20, axis: yaw, yaw_deg: 40, duration_s: 1.0}]"]}
columns:
  - {metric: undetected, reduce: sum, from_s: 20, to_s: 23, stats: [sum], title: "frames without detection, 20–23 s"}
  - {metric: true_yaw_deg, reduce: max_abs, from_s: 20, to_s: 23, stats: [max], title: "max true yaw, 20–23 s [deg]"}
  - {metric: lost_marker_s, stats: [max], title: "lost in all [s]"}
  - {metric: transitions, from_s: 19, title: "what happened (transitions after 19 s)"}
