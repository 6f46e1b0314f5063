%YAML:1.0
# Bad input fixture: malformed YAML (unclosed list, broken indentation).
---
image_width: 640
image_height: 480
K1: !!opencv-matrix
   rows: 3
   cols: 3
  dt: d
   data: [ 400., 0., 319.5, 0., 400.,
