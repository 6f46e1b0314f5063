name: bad
duration_s: 10
start: {position_m: [0.0, 0.0, 0.4]}
controller: {kp_surge_v_per_m: fast}
