# Two groups of wings swap sides: four wings start in a block left of the leader and
# four in a block right of it, and each group's slots are the other side's. The blocks
# cross each other behind the leader, eight vehicles in one plane at once, every wing
# head on to one of the other group. A stress test of the safety scheme with many
# simultaneous conflicts: `safety: verified` (the default here) keeps every pair at
# least D = 5 m apart whichever solver runs; with `--set safety=none` two wings come
# within 2.0 m (pre-dmpc-de), 0.92 m (nlopt:slsqp) and 0.10 m (ipopt)
# (docs/safety-figures-draft.md).
name: group-swap
description: two groups of four wings swap sides behind the leader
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
  vehicle_defaults: {expected_speed_mps: 80, max_speed_mps: 90}
  vehicles:
    - {name: uav1, start_m: [0, 0, 60], heading_deg: 0, max_speed_mps: 80}
    # the left group (y > 0)
    - {name: uav2, start_m: [-60, 60, 60], heading_deg: 0}
    - {name: uav3, start_m: [-60, 100, 60], heading_deg: 0}
    - {name: uav4, start_m: [-100, 60, 60], heading_deg: 0}
    - {name: uav5, start_m: [-100, 100, 60], heading_deg: 0}
    # the right group (y < 0)
    - {name: uav6, start_m: [-60, -60, 60], heading_deg: 0}
    - {name: uav7, start_m: [-60, -100, 60], heading_deg: 0}
    - {name: uav8, start_m: [-100, -60, 60], heading_deg: 0}
    - {name: uav9, start_m: [-100, -100, 60], heading_deg: 0}
  formation:
    # uav2..uav5 take the right group's places, uav6..uav9 the left group's.
    slots: [[-60, -60, 0], [-60, -100, 0], [-100, -60, 0], [-100, -100, 0],
            [-60, 60, 0], [-60, 100, 0], [-100, 60, 0], [-100, 100, 0]]
