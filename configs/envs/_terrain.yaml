# Any URDF on heightfield terrain: make("terrain", urdf=PATH). No reference gait (the style
# terms then reward holding the standing pose); falls end episodes through the root link.
robot: quadruped
terrain: {}
