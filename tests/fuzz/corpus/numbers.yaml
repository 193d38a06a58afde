#set seed=18446744073709551616
#set duration_s=1e400
plugin: rendezvous
seed: -1
duration_s: .inf
base_period_s: 1e-400
horizon: {steps: 9223372036854775808, dt_s: +0.5}
problem: {goal: {shape: point, center_m: [.nan, 1e308]}}
