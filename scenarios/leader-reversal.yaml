# The fleet starts formed in a gable heading east, and the leader's destination is
# behind it: the leader turns through 180 degrees and the wings swing round with their
# slots, the outer wings across the inner ones' paths and the inner ones close to the
# leader's turn. A stress test of the safety scheme in a tight collective turn:
# `safety: verified` (the default here) keeps every pair at least D = 5 m apart
# whichever solver runs; with `--set safety=none` ipopt brings two vehicles within
# 4.4 m (docs/safety-figures-draft.md).
name: leader-reversal
description: a formed gable whose leader turns back through 180 degrees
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
  destination_m: [-5000, 0]   # behind the fleet
  collision_radius_m: 5
  vehicle_defaults: {expected_speed_mps: 80, max_speed_mps: 90}
  vehicles:                   # each wing in its slot
    - {name: uav1, start_m: [0, 0, 60], heading_deg: 0, max_speed_mps: 80}
    - {name: uav2, start_m: [-50, 50, 60], heading_deg: 0}
    - {name: uav3, start_m: [-50, -50, 60], heading_deg: 0}
    - {name: uav4, start_m: [-100, 100, 60], heading_deg: 0}
    - {name: uav5, start_m: [-100, -100, 60], heading_deg: 0}
  formation:
    slots: [[-50, 50, 0], [-50, -50, 0], [-100, 100, 0], [-100, -100, 0]]
