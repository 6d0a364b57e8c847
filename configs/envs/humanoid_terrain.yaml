# The humanoid on the paper's terrain; a small biped, so slopes and steps are gentler. Its
# reference gait lifts the feet only a few centimetres, so the first row's stairs are 2 cm.
extends: humanoid_flat
terrain:
  max_slope: 0.25
  min_step: 0.02
  max_step: 0.08
  max_rough: 0.04
domain_rand:
  variants: 8
  push_interval_s: 15.0
  push_velocity: 0.3
  added_mass_range: [-0.3, 0.3]
