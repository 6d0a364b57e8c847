# Unitree Go1 (the `robots` extra: example-robot-data) walking forward on a plane. Nothing here
# is Go1's own: its pose, gains, feet, trot, terminations and target speed are derived from its
# URDF (`mademos describe go1` prints them; any part written here wins).
robot: go1
