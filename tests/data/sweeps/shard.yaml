# Tiny sweep of 4 cells for the shard and campaign tests (tests/report/sweep_shard_test.cc,
# tests/apps/cli_sweep_shard_test.cc, tests/campaign/campaign_test.sh): a second or two.
# 4 cells over 3 shards: shard 1 runs cells 0 and 3, shard 2 cell 1, shard 3 cell 2.
seed: 5
poses: 2
frames: 3
generations: 20
estimators: [rmga, blob]
disturbances:
  - kind: clean
  - kind: occlusion
    sphere: red
    severities: [0.5]
  - kind: noise
    severities: [4]
  - kind: no_marker_away
    severities: [2]
