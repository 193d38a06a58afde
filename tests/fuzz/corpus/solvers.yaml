#set solver.name=ipopt
#set solver.options.linear_solver=ma27
plugin: rendezvous
duration_s: 1
horizon: {steps: 2, dt_s: 0.5}
solver: {name: nlopt:slsqp, options: {population: 2000000000, max_iterations: -1}}
network: {type: range, range_m: 0}
problem: {goal: {shape: polygon, center_m: [0, 0], radius_m: 1}, agents: [{name: a, position_m: [0, 0]}, {name: b, position_m: [0, 0]}]}
