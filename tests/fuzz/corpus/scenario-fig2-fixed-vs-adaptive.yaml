# Fig. 2: circle guidance for a 100 m/s and a 200 m/s vehicle on a 100 m circle with
# the adaptive lead angle (CTFAP). The fixed-lambda baseline of Fig. 2a is the same
# scenario with --set problem.assembly.lambda=0.1. Readings (docs/formation.md): the
# guidance period is 0.1 s; neither vehicle could hold R = 100 m within 36 deg/s, so
# this scenario lifts the heading-rate limit to 180 deg/s (V/R is 57 and 115 deg/s).
# The vehicles share the orbit and do not interact: circle guidance listens to no one.
name: fig2-fixed-vs-adaptive
description: Bian, Sun & Sun 2019, Fig. 2 - fixed against adaptive lambda at 100 and 200 m/s
plugin: formation
seed: 1
duration_s: 60
base_period_s: 0.1
horizon: {steps: 5, dt_s: 0.5}   # unused: no vehicle runs DMPC here
problem:
  assembly:
    orbit: {centre_m: [0, 0], radius_m: 100, altitude_m: 100, direction: ccw}
    lambda: adaptive
    tolerance: 0.01
    guidance_period_s: 0.1
  vehicle_defaults: {max_speed_mps: 250, max_heading_rate_dps: 180}
  vehicles:
    - {name: v100, start_m: [-300, -200, 100], heading_deg: 0, expected_speed_mps: 100}
    - {name: v200, start_m: [-300, 200, 100], heading_deg: 0, expected_speed_mps: 200}
