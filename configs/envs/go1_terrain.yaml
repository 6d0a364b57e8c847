# Go1 on the paper's terrain, its step and bump heights scaled from the bundled quadruped's by
# leg length (derived).
extends: go1_flat
terrain: {}
domain_rand:
  variants: 8
  push_interval_s: 15.0
