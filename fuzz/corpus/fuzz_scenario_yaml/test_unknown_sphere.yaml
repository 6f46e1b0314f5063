name: bad
duration_s: 10
start: {position_m: [0.0, 0.0, 0.4]}
disturbances:
  occluders:
    - {start_s: 1, duration_s: 2, sphere: purple}
