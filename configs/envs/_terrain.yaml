# Any URDF on heightfield terrain: make("terrain", urdf=PATH). No reference gait: for any robot
# but this file's own, the style reward is gait_pose holding the standing pose and gait_contact
# is off (envs/registry.py); falls end episodes through the root link. The robot is the
# default, the bundled quadruped.
terrain: {}
