plugin: fovehicle_defaultsrmation
duration_s: &d
 2base_posts: {formation.effort: *d}
problem:
  destinble, spacing_m: 50}
