# The quadruped on the paper's terrain: up-slopes, down-slopes, rough ground, plus stairs.
extends: quadruped_flat
terrain: {}
domain_rand:
  variants: 8
  push_interval_s: 15.0
