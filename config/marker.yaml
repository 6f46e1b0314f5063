# stereodock default marker (docs/files.md): three coloured spheres of 40 mm diameter on arms at
# 120 deg. Lengths in metres in the marker frame M, hues in degrees (HSV), gates in 0..1.
# Every key is required; unknown keys are errors.
spheres:
  - name: red          # unique
    hue_deg: 0         # hue centre, 0..360
    hue_tol_deg: 20    # accepted |hue - hue_deg|, wrapping at 360
    center_m: [0.0, 0.0, -0.075]   # in M
    radius_m: 0.020
  - name: green
    hue_deg: 120
    hue_tol_deg: 25
    center_m: [0.0, -0.065, 0.0375]
    radius_m: 0.020
  - name: blue
    hue_deg: 240
    hue_tol_deg: 25
    center_m: [0.0, 0.065, 0.0375]
    radius_m: 0.020
saturation_min: 0.35   # 0..1, below it a pixel matches no sphere
value_min: 0.15        # 0..1
