# Model-mismatch sweep on a distorted rig (docs/mismatch.md): the independent validation set's rig
# (docs/validation.md; not part of this repository, read in place from
# ../shared/validation/calib.yaml, never copied: k1 ≈ −0.14, f ≈ 450 px,
# baseline 140 mm, the right camera toed in by 0.8°). mismatch_distortion = the fraction of the
# lens distortion the estimators ignore (1: they model pinhole cameras). A 1 % focal error on
# this rig for comparison with sweeps/mismatch.yaml.
# `stereodock sweep sweeps/mismatch_distortion.yaml --out out/sweep-mismatch-distortion --threads 2`
calibration: ../../shared/validation/calib.yaml   # relative to this file
docs: [docs/mismatch.md, docs/robustness.md]
seed: 1
poses: 100
frames: 10
generations: 30
marker_distance_m: [0.4, 0.9]
yaw_abs_deg: 10
roll_pitch_abs_deg: 2
false_lock_mm: 20
estimators: [rmga, blob]
disturbances:
  - kind: clean
  - kind: mismatch_distortion
    severities: [0.25, 0.5, 1]
  - kind: mismatch_focal
    severities: [1]
