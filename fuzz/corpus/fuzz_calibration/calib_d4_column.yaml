%YAML:1.0
# Valid fixture: D1 and D2 as 4x1 columns (k1, k2, p1, p2).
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
   rows: 4
   cols: 1
   dt: d
   data: [ -0.1, 0.01, 0.001, -0.001 ]
K2: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 400., 0., 3.1950000000000000e+02, 0., 400.,
       2.3950000000000000e+02, 0., 0., 1. ]
D2: !!opencv-matrix
   rows: 4
   cols: 1
   dt: d
   data: [ -0.1, 0.01, 0.001, -0.001 ]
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
