# Fleet-scale scenario on a range-limited network: 10 000 fixed-wing UAVs from random,
# seeded, collision-free starts (at least 30 m apart) behind the leader into a filled
# block of 50 m spacing. The box keeps Table 7's density, as fleet-1000 does (about
# 43 600 m^2 a wing: 15 761 m x 27 828 m). Each vehicle hears only those within 500 m
# (about 18 at this density), so the loop, the network and a run shared between MPI
# ranks grow with each vehicle's neighbours, not with the fleet (docs/performance.md).
# The heartbeat is relayed from vehicle to vehicle (groups cut off from every path to the
# leader take one of their own), but the leader's predictions reach only the wings
# within its range: the others have no slot to fly to and cruise on their heading and
# speed terms. Their altitude is then free (eq. 3-10 has no altitude term),
# so collisions are constraints here: every plan keeps the floor (min_altitude_m) and
# 2D from the neighbours it hears. Like fleet-1000 it is a timing and scale scenario,
# not one that forms; 5 s is 10 decision steps, about 8 minutes on 2 threads here.
name: fleet-10000
description: 10 000 UAVs from random starts on a 500 m network
plugin: formation
seed: 1
duration_s: 5
base_period_s: 0.1
horizon: {steps: 5, dt_s: 0.5}
solver: {name: pre-dmpc-de}
network: {type: range, range_m: 500}
costs:                       # Table 5: alpha, beta, r, h
  formation.slot_tracking: 100
  formation.effort: 10
  formation.heading: 50
  formation.speed: 50
problem:
  destination_m: [100000, 0]    # far enough that no run reaches it (eq. 3-10 has no arrival behaviour)
  collision_radius_m: 5
  collision: constraint         # formation.separation and formation.floor as constraints
  leader_holds_altitude: false  # eq. 3-10: altitude free, as the paper computed it
  formation_threshold_m: 74992.5      # 7.5 m per wing, as table7-* and fleet-1000
  vehicle_defaults: {expected_speed_mps: 80, max_speed_mps: 90}
  random_start:
    count: 10000
    leader_start_m: [0, 0, 60]
    x_m: [-15811, -50]
    y_m: [-13914, 13914]
    h_m: [55, 65]
    heading_deg: [-15, 15]
    min_separation_m: 30
  formation: {shape: block, spacing_m: 50}
