# humanoid_move_stick on flat ground.
extends: humanoid_move_stick
terrain: null
