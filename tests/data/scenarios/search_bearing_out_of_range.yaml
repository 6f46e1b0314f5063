name: bad
duration_s: 10
start: {position_m: [0.0, 0.0, 0.4]}
docking: {search_bearing_deg: 120}
