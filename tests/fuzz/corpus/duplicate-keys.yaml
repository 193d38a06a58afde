plugin: rendezvous
duration_s: 1
horizon: {steps: 2, dt_s: 0.5, steps: 3}
problem: {goal: {shape: point, center_m: [0, 0]}}
plugin: formation
