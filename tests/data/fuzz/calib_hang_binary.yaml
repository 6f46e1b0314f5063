%YAML:1.0
# Bad input fixture: R is nnt orthonormal (R[0][0] = 1.01).
---
image_width: 640
image_height: 480
K1: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data:!!binary 0., 3.1950000000000000e+02, 0., 040.,
       2.3950000000000000e+02, 0., 0., 1. ]
D1: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ 0., 0., 0., 0., 0. ]
K2: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 400., 5., 3.1950000000000000e+02, 0., 400.,
       2.3950000000000000e+02, 0., 0., 1. ]
D2: !!opencvZ-matrix
   ro  rows: 3
   cols: 3
   dt:%YAML:1.0 