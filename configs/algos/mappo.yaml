# MAPPO: one MLP per branch, local observation -> the branch's own motors.
actor_hidden: [256, 128, 64]
