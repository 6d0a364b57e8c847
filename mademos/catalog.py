"""The registered envs' names (one YAML file each in `mademos/configs/envs/`) and their
Gymnasium ids, known without importing MuJoCo or the envs: `import mademos` registers every env
NAME as `mademos/NAME-v0` with entry points that load the envs on first `gymnasium.make`."""

from __future__ import annotations

from importlib import resources
from pathlib import Path

import gymnasium as gym

NAMESPACE, VERSION = "mademos", 0
SINGLE_ROBOT = "mademos.envs.gymnasium_env:SingleRobotEnv"
BATCHED = "mademos.envs.gymnasium_env:batched"


def env_config_dir() -> Path:
    return Path(str(resources.files("mademos.configs") / "envs"))


def registered() -> list[str]:
    """Names of the registered envs (`quadruped_flat`, `humanoid_terrain`, ...); `terrain`
    (any URDF, given as `urdf=`) is always available too."""
    return sorted(p.stem for p in env_config_dir().glob("*.yaml") if not p.stem.startswith("_"))


def env_id(name: str) -> str:
    """The Gymnasium id of env `name`: `mademos/NAME-v0`."""
    return f"{NAMESPACE}/{name}-v{VERSION}"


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
