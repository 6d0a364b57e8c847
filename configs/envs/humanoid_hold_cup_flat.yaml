# humanoid_hold_cup on flat ground.
extends: humanoid_hold_cup
terrain: null
