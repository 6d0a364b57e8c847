# humanoid_move_box on flat ground.
extends: humanoid_move_box
terrain: null
