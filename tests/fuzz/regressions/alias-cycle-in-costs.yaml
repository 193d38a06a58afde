plugin: formation
duration_s: 2
horizon: {steps: 4, dt_s: 0.5}
costs: &c
  a: *c
