# paper-sim2 with the wings' slots swapped left for right: uav2 and uav3 (and uav4 and
# uav5) must cross each other's path to reach their slots, head on and in mirror image.
# A stress test of collision handling under the Jacobi exchange of step-(k-1)
# predictions; compare problem.collision: penalty (default) with constraint.
name: crossing-wings
description: paper-sim2 with every wing's slot on the other side of the leader
plugin: formation
seed: 1
duration_s: 50
base_period_s: 0.1
horizon: {steps: 5, dt_s: 0.5}
solver: {name: pre-dmpc-de}
costs:                       # Table 5: alpha, beta, r, h
  formation.slot_tracking: 100
  formation.effort: 10
  formation.heading: 50
  formation.speed: 50
problem:
  destination_m: [5000, 0]
  collision_radius_m: 5
  leader_holds_altitude: false  # as paper-sim2, whose figures docs/results.md quotes
  collision: penalty
  vehicle_defaults: {expected_speed_mps: 80, max_speed_mps: 90}
  vehicles:
    - {name: uav1, start_m: [0, 0, 60], heading_deg: 0, max_speed_mps: 80}
    - {name: uav2, start_m: [-100, 100, 60], heading_deg: 0}
    - {name: uav3, start_m: [-100, -100, 60], heading_deg: 0}
    - {name: uav4, start_m: [-200, 200, 60], heading_deg: 0}
    - {name: uav5, start_m: [-200, -200, 60], heading_deg: 0}
  formation:
    slots: [[-50, -50, 0], [-50, 50, 0], [-100, -100, 0], [-100, 100, 0]]
