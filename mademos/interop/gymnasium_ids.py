"""`import mademos` registers every env NAME with Gymnasium as `mademos/NAME-v0`, with entry
points that load the envs (and MuJoCo) on the first `gymnasium.make`."""

from __future__ import annotations

import gymnasium as gym

from mademos.env_names import env_id, registered

SINGLE_ROBOT = "mademos.envs.gymnasium_env:SingleRobotEnv"
BATCHED = "mademos.envs.gymnasium_env:batched"


def register_gymnasium_ids() -> None:
    """Registers every env with Gymnasium (one already registered is left as it is)."""
    for name in registered():
        if env_id(name) not in gym.registry:
            gym.register(
                id=env_id(name),
                entry_point=SINGLE_ROBOT,
                vector_entry_point=BATCHED,
                kwargs={"name": name},
            )
