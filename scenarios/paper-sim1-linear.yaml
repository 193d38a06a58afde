# Paper simulation 1 (Table 2), the linear-assembly baseline: five UAVs take off from the
# origin one second apart and climb out straight along the runway; each hands over to
# DMPC at the assembly altitude and uses its extra speed (70 against 60 m/s) to close up
# to its slot behind the leader. Compare paper-sim1-circular.yaml (Table 3). The paper
# gives no DMPC settings for this simulation: they are simulation 3's (Table 8).
# Readings (docs/formation.md): the ground roll ends at 20 m/s; the climb-out levels off
# at 100 m, the circular run's orbit altitude; the climb aims 2 s ahead; "stable" is
# every wing within 5 m of its slot for 5 s.
name: paper-sim1-linear
description: Bian, Sun & Sun 2019, simulation 1 - linear assembly and formation (Table 3)
plugin: formation
seed: 1
duration_s: 60
base_period_s: 0.1
horizon: {steps: 5, dt_s: 0.5}
solver: {name: pre-dmpc-de}
costs:                       # Table 8: alpha, beta, r, h
  formation.slot_tracking: 100
  formation.effort: 10
  formation.heading: 10
  formation.speed: 1
problem:
  destination_m: [5000, 0]
  collision_radius_m: 5
  leader_holds_altitude: false  # eq. 3-10: altitude free, as the paper computed it
  mission:
    assembly: line
    altitude_m: 100
    altitude_lookahead_s: 2   # the climb's time constant (not given by the paper)
  vehicle_defaults: {expected_speed_mps: 60, max_speed_mps: 70}
  vehicles:
    - {name: uav1, start_m: [0, 0, 0], departure_s: 1}
    - {name: uav2, start_m: [0, 0, 0], departure_s: 2}
    - {name: uav3, start_m: [0, 0, 0], departure_s: 3}
    - {name: uav4, start_m: [0, 0, 0], departure_s: 4}
    - {name: uav5, start_m: [0, 0, 0], departure_s: 5}
  formation:
    slots: [[-50, 50, 0], [-50, -50, 0], [-100, 100, 0], [-100, -100, 0]]
