name: bad
duration_s: 10
start: {position_m: [0.0, 0.0, 0.4]}
disturbances:
  pushes:
    - {time_s: 5, axis: x, duration_s: -1.5}
