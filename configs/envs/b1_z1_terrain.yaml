# B1 with its Z1 arm on the paper's terrain, step heights scaled from the bundled quadruped's by
# leg length (derived).
extends: b1_z1_flat
terrain: {}
domain_rand:
  variants: 8
  push_interval_s: 15.0
