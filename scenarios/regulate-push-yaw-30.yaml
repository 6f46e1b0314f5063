# Regulation with one yaw push of 30 deg within 1 s (30 deg/s, twice the paper's 15 deg/s of
# Fig. 22) at 20 s. At that rate the estimator's tracking falls behind the image motion and
# the marker is lost mid-view (bearing ~3 deg); the vehicle keeps turning to ~30 deg. Lost
# while turning (its bearing and yaw in H both moving faster than search_turning_deg_s), it
# is searched by yawing back and found ~1.3 s into the search, then regulated again
# (docs/docking.md "Why a marker lost mid-view while the vehicle turns is searched too").
name: regulate-push-yaw-30
description: regulating through a yaw push of 30 deg in 1 s (twice the paper's rate)
mode: regulate
duration_s: 50
seed: 1
start:
  position_m: [0.65, 0.0, 0.417]
  yaw_deg: 0
estimator:
  generations: 9
  latency_ms: 33.3
disturbances:
  pushes:
    - {time_s: 20, axis: yaw, yaw_deg: 30, duration_s: 1.0}
