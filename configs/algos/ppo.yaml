# Centralized PPO: one MLP on the global observation -> all motors.
actor_hidden: [512, 256, 128]
