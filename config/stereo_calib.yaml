%YAML:1.0
# stereodock default stereo rig (docs/files.md), OpenCV cv::FileStorage stereo format:
# image size in px; K1, K2 pinhole matrices (px); D1, D2 distortion k1 k2 p1 p2 k3;
# X_right = R * X_left + T with T in metres (baseline 0.16 m, cameras parallel).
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
   cols: 5
   dt: d
   data: [ 0., 0., 0., 0., 0. ]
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
