# G1 on the paper's terrain, slopes and step heights scaled from the bundled humanoid's by leg
# length (derived).
extends: g1_flat
terrain: {}
domain_rand:
  variants: 8
  push_interval_s: 15.0
