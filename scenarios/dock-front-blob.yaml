# Docking from the front, as dock-front, with the classical baseline estimator (colour
# blobs, triangulation, Umeyama fit; docs/baseline.md) instead of the RM-GA, for the
# comparison of issue 4.
name: dock-front-blob
description: docking from the front with the blob + triangulation baseline estimator
mode: dock
duration_s: 120
stop_after_docked_s: 5
seed: 1
start:
  position_m: [-0.15, 0.0, 0.42]
  yaw_deg: 0
estimator:
  kind: blob
  latency_ms: 33.3
