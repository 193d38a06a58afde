# Ten vehicles from random, seeded starts packed close behind the leader: any two starts
# only 15 m (3 D) apart, in a box of 60 m x 60 m x 10 m, into a gable with 40 m spacing.
# Every wing is within a few D of several others from the first tick, so every plan any
# solver proposes is near someone's committed plan. The headings lie within 2 degrees of
# each other and the speeds are moderate (40 m/s): the committed plans at the start (a
# straight stop, 160 m at 5 m/s^2) then stay apart for every seed (2 degrees over 160 m
# close a pair by at most 5.6 m of its 15 m), which `safety: verified` checks and
# otherwise refuses to start ("safety: verified cannot start: agents ... each stopping
# from its start, come within ..."). A stress test of the safety scheme when conflicts
# are the rule; with `--set safety=none` nlopt:slsqp brings two wings within 2.0 m and
# one down to 9.7 m, below the 20 m floor (docs/safety-figures-draft.md). The seed
# moves the starts.
name: packed-10
description: ten UAVs from densely packed random starts into a gable
plugin: formation
seed: 1
duration_s: 40
base_period_s: 0.1
horizon: {steps: 5, dt_s: 0.5}
solver: {name: pre-dmpc-de}
safety: verified
costs:                       # Table 5: alpha, beta, r, h
  formation.slot_tracking: 100
  formation.effort: 10
  formation.heading: 50
  formation.speed: 50
problem:
  destination_m: [5000, 0]
  collision_radius_m: 5
  formation_threshold_m: 67.5   # 7.5 m per wing (30 m for 4 wings, Fig. 11)
  vehicle_defaults: {expected_speed_mps: 40, max_speed_mps: 50}
  random_start:
    count: 10
    leader_start_m: [0, 0, 60]
    x_m: [-70, -10]
    y_m: [-30, 30]
    h_m: [55, 65]
    heading_deg: [-1, 1]
    min_separation_m: 15
  formation: {shape: gable, spacing_m: 40}
