# The humanoid walking on terrain with a box held in front in both hands (the paper's
# move-box transfer task). The box is 16 x 24 x 16 cm and 0.5 kg, about a tenth of the robot.
extends: humanoid_terrain
held_object:
  name: box
  shape: box
  size: [0.08, 0.12, 0.08]
  mass: 0.5
  held_position: [0.2, 0.0, 0.15]
  hands: {left_hand: [0.0, 0.145, 0.0], right_hand: [0.0, -0.145, 0.0]}
  grip_force: 15.0
  compensate_gravity: false  # the paper's controller: the posture alone
rewards:
  scales: {object_held: 0.5, object_offset: -5.0}
