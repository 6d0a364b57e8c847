# Unitree B1 with a Z1 arm on its back (the `robots` extra: example-robot-data) walking forward
# on a plane, the arm holding its pose: the paper's quadruped with an arm, as a real robot. Its
# pose, gains, feet, trot, terminations and target speed are derived from its URDF
# (`mademos describe b1_z1` prints them; any part written here wins).
robot: b1_z1
