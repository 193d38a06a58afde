# Six ground robots start in two rows west of the origin and take the vertices of a
# hexagon of radius 3 m around a point that drives east at 0.5 m/s. The problem type
# comes from the plugin in this directory, built against an installed skein:
#
#   skein run hexagon.yaml --plugin build-unicycle/libskein_unicycle.so
#
# (a scenario may also name it, `plugins: [path relative to this file]`, once built).
name: unicycle-hexagon
description: six unicycle robots form a hexagon around a point moving east
plugin: unicycle
seed: 3
duration_s: 20
base_period_s: 0.1
horizon: {steps: 5, dt_s: 0.5}
solver:
  name: unicycle:coordinate-search   # the plugin's own; --solver picks any other by name
  options: {max_evaluations: 2000}
network: {type: all-to-all}
problem:
  max_speed_mps: 2.0
  max_turn_rate_rps: 1.5
  separation_m: 1.0
  separation_activation_m: 2.0
  formed_tolerance_m: 0.3
  formation: {radius_m: 3.0, rotation_deg: 0}
  reference: {start_m: [0, 0], velocity_mps: [0.5, 0]}
  robots:
    - {name: u1, position_m: [-6, 2], heading_deg: 0}
    - {name: u2, position_m: [-6, 0], heading_deg: 0}
    - {name: u3, position_m: [-6, -2], heading_deg: 0}
    - {name: u4, position_m: [-9, 2], heading_deg: 0}
    - {name: u5, position_m: [-9, 0], heading_deg: 0}
    - {name: u6, position_m: [-9, -2], heading_deg: 0}
