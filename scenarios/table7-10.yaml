# Table 7 scaling scenario: 10 fixed-wing UAVs from random, seeded, collision-free starts
# (at least 30 m apart) behind the leader into a generalised gable with 50 m spacing; no
# assembly phase. Slots go to wings by least summed squared distance. Weights as
# paper-sim2 (Table 5).
name: table7-10
description: Table 7 scaling - 10 UAVs into a gable
plugin: formation
seed: 1
duration_s: 50
base_period_s: 0.1
horizon: {steps: 5, dt_s: 0.5}
solver: {name: de}
costs:
  formation.slot_tracking: 100
  formation.effort: 10
  formation.heading: 50
  formation.speed: 50
problem:
  destination_m: [10000, 0]     # far enough that no run reaches it (eq. 3-10 has no arrival behaviour)
  collision_radius_m: 5
  leader_holds_altitude: false  # eq. 3-10: altitude free, as the paper computed it
  formation_threshold_m: 67.5        # 7.5 m per wing (30 m for 4 wings, Fig. 11)
  vehicle_defaults: {expected_speed_mps: 80, max_speed_mps: 90}
  random_start:
    count: 10
    leader_start_m: [0, 0, 60]
    x_m: [-400, -50]
    y_m: [-350, 350]
    h_m: [55, 65]
    heading_deg: [-15, 15]
    min_separation_m: 30
  formation: {shape: gable, spacing_m: 50}
