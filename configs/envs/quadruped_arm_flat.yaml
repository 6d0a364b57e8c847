# The quadruped with a 3-motor arm on its trunk; the arm holds its folded pose while trotting.
extends: quadruped_flat
robot: quadruped_arm
termination:
  contact_links: [trunk, arm_base]
  penalized_links: [thigh, calf, hip, arm_upper, arm_lower, arm_gripper]
