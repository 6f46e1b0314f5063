name: bad
duration_s: 10
start: {position_m: [0.0, 0.0, 0.4]}
faults:
  nan_pose:
    - {start_s: 2, duration_s: -1}
