# Eight planar double integrators on a 20 m circle each drive to the point opposite:
# every path crosses the centre at once, the symmetric encounter in which two agents
# that decide alike could wait on each other for ever. `safety: verified` (the default
# here) keeps every pair at least the 2 m safety distance apart and breaks the tie by a
# priority that rotates with the tick (docs/reliability.md). Its margin is 0.25 m, not
# the default D: the solvers' constraints see the robots' paths as straight lines
# between plan samples 0.5 s apart, and each path strays from that line by at most
# A dt^2 / 8 = 0.09 m; asking for D more starves them in the crowd at the centre (seed
# 1 with the default: 541 of 960 solves found no feasible plan and the robots stalled).
name: swap-8
description: eight double integrators swap to the antipodal point through the centre
plugin: rendezvous
seed: 1
duration_s: 60
base_period_s: 0.1
horizon: {steps: 5, dt_s: 0.5}
solver:
  name: de
  options: {population: 30, max_generations: 200}
compare:                      # `skein compare scenarios/swap-8.yaml` runs these
  solvers: [de, {name: de, options: {crossover_rate: 0.9}}, shade, pso]
network: {type: all-to-all}
safety: {scheme: verified, margin_m: 0.25}
problem:
  max_acceleration_mps2: 2.0
  max_speed_mps: 4.0
  safety_distance_m: 2.0
  collision_activation_m: 5.0
  arrival_tolerance_m: 0.5
  goal: {shape: polygon, center_m: [0, 0], radius_m: 20.0, rotation_deg: 0}
  agents:
    - {name: r1, position_m: [20, 0], slot: 4}
    - {name: r2, position_m: [14.1421, 14.1421], slot: 5}
    - {name: r3, position_m: [0, 20], slot: 6}
    - {name: r4, position_m: [-14.1421, 14.1421], slot: 7}
    - {name: r5, position_m: [-20, 0], slot: 0}
    - {name: r6, position_m: [-14.1421, -14.1421], slot: 1}
    - {name: r7, position_m: [0, -20], slot: 2}
    - {name: r8, position_m: [14.1421, -14.1421], slot: 3}
