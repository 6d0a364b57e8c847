extends: quadruped_arm_flat
terrain: {}
domain_rand:
  variants: 8
  push_interval_s: 15.0
