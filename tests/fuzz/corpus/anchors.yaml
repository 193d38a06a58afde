plugin: formation
duration_s: &d 2
base_period_s: 0.1
horizon: &h {steps: 2, dt_s: 0.5}
solver: {name: pso}
costs: {formation.effort: *d}
problem:
  destination_m: [1000, 0]
  vehicle_defaults: &v {expected_speed_mps: 80, max_speed_mps: 90}
  vehicles:
    - {name: leader, position_m: [0, 0, 60], heading_deg: 0}
    - {name: w1, position_m: [-50, 20, 60], heading_deg: 0}
  formation: {shape: gable, spacing_m: 50}
