# Paper simulation 2 (Tables 5 and 6): five fixed-wing UAVs reconfigure into a gable
# behind the leader while it heads for (5000, 0). Readings (docs/formation.md): Table 6
# repeats UAV2's rows for UAV3, so UAV3 mirrors UAV2 as Table 9 shows; every vehicle
# starts at its expected speed; eta = 1e4 and D = 5 m are not given by the paper.
name: paper-sim2
description: Bian, Sun & Sun 2019, simulation 2 - DMPC formation reconfiguration
plugin: formation
seed: 1
duration_s: 50
base_period_s: 0.1
horizon: {steps: 5, dt_s: 0.5}
solver: {name: de}
costs:                       # Table 5: alpha, beta, r, h
  formation.slot_tracking: 100
  formation.effort: 10
  formation.heading: 50
  formation.speed: 50
problem:
  destination_m: [5000, 0]
  collision_radius_m: 5
  leader_holds_altitude: false  # eq. 3-10: altitude free, as the paper computed it
  vehicle_defaults: {expected_speed_mps: 80, max_speed_mps: 90}
  vehicles:
    - {name: uav1, start_m: [0, 0, 60], heading_deg: 0, max_speed_mps: 80}
    - {name: uav2, start_m: [-100, 100, 60], heading_deg: 0}
    - {name: uav3, start_m: [-100, -100, 60], heading_deg: 0}
    - {name: uav4, start_m: [-200, 200, 60], heading_deg: 0}
    - {name: uav5, start_m: [-200, -200, 60], heading_deg: 0}
  formation:
    slots: [[-50, 50, 0], [-50, -50, 0], [-100, 100, 0], [-100, -100, 0]]
