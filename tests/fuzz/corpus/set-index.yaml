#set problem.agents[1].position_m=[5, 5]
#set problem.agents[0].slot=1
#set horizon.steps=3
#set solver.options.population=8
name: r2
plugin: rendezvous
duration_s: 1
horizon: {steps: 2, dt_s: 0.5}
solver: {name: de, options: {population: 10, max_generations: 5}}
problem:
  goal: {shape: point, center_m: [0, 0]}
  agents:
    - {name: a, position_m: [1, 1], slot: 0}
    - {name: b, position_m: [-1, 1], slot: 1}
