# The humanoid walking on terrain with a cup of water in its left hand (the paper's hold-cup
# transfer task): 0.25 kg, 7 cm wide; tilted 0.4 rad from upright it spills. The right arm is
# free.
extends: humanoid_terrain
held_object:
  name: cup
  shape: cylinder
  size: [0.035, 0.05]
  mass: 0.25
  held_position: [0.2, 0.11, 0.12]
  hands: {left_hand: [0.0, 0.06, 0.0]}
  grip_force: 8.0
  compensate_gravity: false  # the paper's controller: the posture alone
  spill_tilt: 0.4
rewards:
  scales: {object_held: 0.5, object_offset: -5.0, object_tilt: -1.0}
