# Unitree G1 (29 motors; the `robots` extra: example-robot-data) walking forward on a plane,
# arms swinging against the legs. Its pose, gains, feet, gait, terminations and target speed are
# derived from its URDF (`mademos describe g1` prints them; any part written here wins).
robot: g1
