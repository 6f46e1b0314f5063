name: bad
duration_s: 10
start: {position_m: [0.0, 0.0, 0.4]}
estimator: {generations: 9, budget_ms: 33}
