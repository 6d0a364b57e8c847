"""mademos.envs: robot assets, MuJoCo model building, terrains, tasks and batched simulation.

`make(name, num_envs=N, seed=S, **overrides)` builds a registered env; `registered()` lists them.
"""

from mademos.envs.registry import make, registered

__all__ = ["make", "registered"]
