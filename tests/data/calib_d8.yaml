%YAML:1.0
# Valid fixture: D1 has 8 coefficients and no distortion_model: the rational model
# (k1 k2 p1 p2 k3 k4 k5 k6); D2 has 5: plumb_bob.
---
image_width: 640
image_height: 480
K1: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 400., 0., 3.1950000000000000e+02, 0., 400.,
       2.3950000000000000e+02, 0., 0., 1. ]
D1: !!opencv-matrix
   rows: 1
   cols: 8
   dt: d
   data: [ 0.1, -0.02, 0.0006, -0.0004, 0.002, 0.3, 0.03, 0. ]
K2: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 400., 0., 3.1950000000000000e+02, 0., 400.,
       2.3950000000000000e+02, 0., 0., 1. ]
D2: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ 0., 0., 0., 0., 0. ]
R: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 1., 0., 0., 0., 1., 0., 0., 0., 1. ]
T: !!opencv-matrix
   rows: 3
   cols: 1
   dt: d
   data: [ -1.6000000000000000e-01, 0., 0. ]
