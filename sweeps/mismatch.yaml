# Model-mismatch sweep (docs/mismatch.md): clean frames rendered with the true rig and marker,
# both estimators built with a perturbed copy (sim/model_mismatch.h). The default rig (f = 400 px,
# baseline 160 mm, no distortion); the distortion kind is in sweeps/mismatch_distortion.yaml.
# Severity units: mismatch_focal = % of fx and fy (`camera`: both, left or right);
# mismatch_principal_point = Δcx in px (`camera`); mismatch_baseline = mm along T;
# mismatch_rotation = deg, the right camera turned about its vertical axis (+ = toe-out);
# mismatch_sphere_center = mm, every centre displaced in a random direction (new per pose);
# mismatch_sphere_radius = mm; mismatch_sphere_hue = deg.
# `stereodock sweep sweeps/mismatch.yaml --out out/sweep-mismatch --threads 2`
docs: [docs/mismatch.md, docs/robustness.md]
seed: 1
poses: 100                   # N per cell
frames: 10                   # K frames per pose for the RM-GA, cold start
generations: 30              # RM-GA generations per frame
marker_distance_m: [0.4, 0.9]
yaw_abs_deg: 10
roll_pitch_abs_deg: 2
false_lock_mm: 20
estimators: [rmga, blob]
disturbances:
  - kind: clean
  - kind: mismatch_focal
    severities: [-2, -1, -0.5, 0.5, 1, 2]
  - kind: mismatch_focal
    camera: right
    severities: [-1, 1]
  - kind: mismatch_principal_point
    camera: right
    severities: [-5, -2, 2, 5]
  - kind: mismatch_principal_point
    camera: both
    severities: [-5, 5]
  - kind: mismatch_baseline
    severities: [-2, -1, -0.5, 0.5, 1, 2]
  - kind: mismatch_rotation
    severities: [-0.3, -0.1, 0.1, 0.3]
  - kind: mismatch_sphere_center
    severities: [0.5, 1]
  - kind: mismatch_sphere_radius
    severities: [-1, -0.5, 0.5, 1]
  - kind: mismatch_sphere_hue
    severities: [-10, 10]
