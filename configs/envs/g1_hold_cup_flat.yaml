# g1_hold_cup on flat ground.
extends: g1_hold_cup
terrain: null
