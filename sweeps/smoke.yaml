# Tiny sweep for the CLI test (tests/apps/cli_sweep_test.cc): seconds, not minutes.
seed: 3
poses: 2
frames: 8
generations: 30
estimators: [rmga, blob]
disturbances:
  - kind: clean
  - kind: occlusion
    sphere: red
    severities: [0.5]
  - kind: no_marker_away
    severities: [3]
