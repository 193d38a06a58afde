# Four planar double integrators start at the corners of a 40 m square and each takes
# the opposite vertex of a 12 m-wide square around the origin, so every path crosses
# the centre: the collision penalty has to sort them out.
name: rendezvous-4
description: four double integrators swap corners through the centre without colliding
plugin: rendezvous
seed: 7
duration_s: 40
base_period_s: 0.1
horizon: {steps: 5, dt_s: 0.5}
solver:
  name: de
  options: {population: 30, max_generations: 200}
network: {type: all-to-all}
problem:
  max_acceleration_mps2: 2.0
  max_speed_mps: 4.0
  safety_distance_m: 2.0
  collision_activation_m: 5.0
  arrival_tolerance_m: 0.5
  goal: {shape: polygon, center_m: [0, 0], radius_m: 6.0, rotation_deg: 45}
  agents:
    - {name: r1, position_m: [20, 20], slot: 2}
    - {name: r2, position_m: [-20, 20], slot: 3}
    - {name: r3, position_m: [-20, -20], slot: 0}
    - {name: r4, position_m: [20, -20], slot: 1}
