name: bad
duration_s: 10
start: {position_m: [0.0, 1.5, 0.4], yaw_deg: 0}
