# G1 walking on terrain with a cup of water in its left hand (the paper's hold-cup transfer
# task, on the real humanoid): 0.25 kg, 7 cm wide; tilted 0.4 rad from upright it spills. The
# right arm is free. The cup is held in front of the pelvis at the height of the bent elbow.
extends: g1_terrain
held_object:
  name: cup
  shape: cylinder
  size: [0.035, 0.05]
  mass: 0.25
  held_position: [0.3, 0.18, 0.12]
  hands: {left_rubber_hand: [0.0, 0.05, 0.0]}
  grip_force: 8.0
  spill_tilt: 0.4
rewards:
  scales: {object_held: 0.5, object_offset: -5.0, object_tilt: -1.0}
