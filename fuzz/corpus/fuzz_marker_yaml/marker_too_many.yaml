# Bad input fixture: 9 spheres, at most 8 are supported.
spheres:
  - name: s0
    hue_deg: 0
    hue_tol_deg: 10
    center_m: [0.0, 0.0, 0.0]
    radius_m: 0.010
  - name: s1
    hue_deg: 40
    hue_tol_deg: 10
    center_m: [0.0, 0.03, 0.0]
    radius_m: 0.010
  - name: s2
    hue_deg: 80
    hue_tol_deg: 10
    center_m: [0.0, 0.06, 0.0]
    radius_m: 0.010
  - name: s3
    hue_deg: 120
    hue_tol_deg: 10
    center_m: [0.0, 0.09, 0.0]
    radius_m: 0.010
  - name: s4
    hue_deg: 160
    hue_tol_deg: 10
    center_m: [0.0, 0.12, 0.0]
    radius_m: 0.010
  - name: s5
    hue_deg: 200
    hue_tol_deg: 10
    center_m: [0.0, 0.15, 0.0]
    radius_m: 0.010
  - name: s6
    hue_deg: 240
    hue_tol_deg: 10
    center_m: [0.0, 0.18, 0.0]
    radius_m: 0.010
  - name: s7
    hue_deg: 280
    hue_tol_deg: 10
    center_m: [0.0, 0.21, 0.0]
    radius_m: 0.010
  - name: s8
    hue_deg: 320
    hue_tol_deg: 10
    center_m: [0.0, 0.24, 0.0]
    radius_m: 0.010
saturation_min: 0.35
value_min: 0.15
