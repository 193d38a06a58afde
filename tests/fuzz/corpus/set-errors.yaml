#set a..b=1
#set problem.agents[9].x=1
#set =3
#set horizon
plugin: rendezvous
duration_s: 1
horizon: {steps: 2, dt_s: 0.5}
problem: {goal: {shape: point, center_m: [0, 0]}, agents: [{name: a, position_m: [0, 0]}]}
