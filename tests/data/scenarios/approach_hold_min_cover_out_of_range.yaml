name: bad
duration_s: 10
start: {position_m: [0.0, 0.0, 0.4]}
docking: {approach_hold: true, approach_hold_min_cover: -0.1}
