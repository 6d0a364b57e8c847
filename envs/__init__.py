"""mademos.envs: robot assets, MuJoCo model building, terrains, tasks and batched simulation."""
