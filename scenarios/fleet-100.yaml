# Fleet-scale scenario: 100 fixed-wing UAVs from random, seeded, collision-free starts
# (at least 30 m apart) behind the leader into a filled block (rows of 10 slots 50 m
# apart, 500 m a side; a 99-wing gable would be 2.5 km deep). The box keeps Table 7's
# density: table7-40 has 850 m x 2000 m for 39 wings, about 43 600 m^2 a wing; here
# 1450 m x 3000 m for 99. pre-dmpc-de with its defaults (the paper's budget: population
# 30, at most 300 generations, the shared stall rule). 60 s does not see the far wings
# formed (they close at 10 m/s); it is a timing and scale scenario (bench/fleet-step).
name: fleet-100
description: 100 UAVs from random starts into a block
plugin: formation
seed: 1
duration_s: 60
base_period_s: 0.1
horizon: {steps: 5, dt_s: 0.5}
solver: {name: pre-dmpc-de}
costs:                       # Table 5: alpha, beta, r, h
  formation.slot_tracking: 100
  formation.effort: 10
  formation.heading: 50
  formation.speed: 50
problem:
  destination_m: [100000, 0]    # far enough that no run reaches it (eq. 3-10 has no arrival behaviour)
  collision_radius_m: 5
  leader_holds_altitude: false  # eq. 3-10: altitude free, as the paper computed it
  formation_threshold_m: 742.5         # 7.5 m per wing, as table7-*
  vehicle_defaults: {expected_speed_mps: 80, max_speed_mps: 90}
  random_start:
    count: 100
    leader_start_m: [0, 0, 60]
    x_m: [-1500, -50]
    y_m: [-1500, 1500]
    h_m: [55, 65]
    heading_deg: [-15, 15]
    min_separation_m: 30
  formation: {shape: block, spacing_m: 50}
