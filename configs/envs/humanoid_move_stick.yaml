# The humanoid walking on terrain with an 80 cm, 0.3 kg stick held across both hands (the
# paper's move-stick transfer task).
extends: humanoid_terrain
held_object:
  name: stick
  shape: capsule
  size: [0.015, 0.4]
  axis: [0.0, 1.0, 0.0]
  mass: 0.3
  held_position: [0.2, 0.0, 0.12]
  hands: {left_hand: [0.0, 0.145, 0.0], right_hand: [0.0, -0.145, 0.0]}
  grip_force: 10.0
  compensate_gravity: false  # the paper's controller: the posture alone
rewards:
  scales: {object_held: 0.5, object_offset: -5.0}
