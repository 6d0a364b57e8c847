# G1 on the paper's terrain, slopes and step heights scaled from the bundled humanoid's by leg
# length (derived).
extends: g1_flat
terrain: {}
domain_rand:
  variants: 8
  push_interval_s: 15.0
# G1 needs twice the paper's budget: at 20M steps two seeds of three walked at 82-84% of the
# target; seed 1 trained on to 40M walks at 101% with 319 of 320 robots up (docs/RESULTS.md)
train:
  runner: {total_steps: 40000000}
