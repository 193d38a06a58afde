# Paper simulation 3 (Tables 8 and 9): the whole mission. Five UAVs take off from the
# origin one second apart, assemble on a 300 m diameter orbit with CTFAP, leave it
# together once all are on it and spaced, and reconfigure into a gable with DMPC on the
# way to (5000, 0). Readings (docs/formation.md): the ground roll ends at 20 m/s; the
# orbit (centre, altitude) is not given: it touches the runway's extension 350 m out at
# 100 m altitude; the climb aims 2 s ahead; "stable" is every wing within 5 m of its slot
# for 5 s.
name: paper-sim3
description: Bian, Sun & Sun 2019, simulation 3 - take-off, circle assembly and reconfiguration
plugin: formation
seed: 1
duration_s: 85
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
    assembly: circle
    altitude_m: 100
    orbit: {centre_m: [350, 150], radius_m: 150, direction: ccw}
    lambda: adaptive
    tolerance: 0.01
    spacing_m: 60
    altitude_lookahead_s: 2   # the climb's time constant (not given by the paper)
  vehicle_defaults: {expected_speed_mps: 60, max_speed_mps: 70}
  vehicles:
    - {name: uav1, start_m: [0, 0, 0], departure_s: 1, max_speed_mps: 60}
    - {name: uav2, start_m: [0, 0, 0], departure_s: 2}
    - {name: uav3, start_m: [0, 0, 0], departure_s: 3}
    - {name: uav4, start_m: [0, 0, 0], departure_s: 4}
    - {name: uav5, start_m: [0, 0, 0], departure_s: 5}
  formation:
    slots: [[-50, 50, 0], [-50, -50, 0], [-100, 100, 0], [-100, -100, 0]]
