name: bad
duration_s: 10
start: {position_m: [0.0, 0.0, 0.4]}
docking: {approach_timeout_s: -5}
