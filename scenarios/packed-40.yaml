# Forty vehicles from random, seeded starts packed close behind the leader: any two
# starts only 15 m (3 D) apart, in a box of 150 m x 150 m x 10 m, into a gable with 20 m
# spacing. Each wing has several others within a few D from the first tick and the
# slots are close too, so conflicts are the rule for the whole run, at the scale of
# Table 7's largest fleet. The headings lie within 2 degrees of each other and the
# speeds are moderate (40 m/s): the committed plans at the start (a straight stop,
# 160 m at 5 m/s^2) then stay apart for every seed (2 degrees over 160 m close a pair
# by at most 5.6 m of its 15 m), which `safety: verified` checks and otherwise refuses
# to start. A stress test of the safety scheme at scale; with `--set
# safety=none` pre-dmpc-de brings two wings within 4.1 m, and nlopt:slsqp within 1.9 m
# and one down to -20.8 m (docs/safety-figures-draft.md). The seed moves the starts.
name: packed-40
description: forty UAVs from densely packed random starts into a gable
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
  formation_threshold_m: 292.5  # 7.5 m per wing (30 m for 4 wings, Fig. 11)
  vehicle_defaults: {expected_speed_mps: 40, max_speed_mps: 50}
  random_start:
    count: 40
    leader_start_m: [0, 0, 60]
    x_m: [-160, -10]
    y_m: [-75, 75]
    h_m: [55, 65]
    heading_deg: [-1, 1]
    min_separation_m: 15
  formation: {shape: gable, spacing_m: 20}
