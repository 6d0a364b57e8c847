"""The registered envs' names (one YAML file each in `mademos/configs/envs/`) and their
Gymnasium ids, known without importing MuJoCo or the envs (`mademos.interop.gymnasium_ids`
registers them)."""

from __future__ import annotations

from importlib import resources
from pathlib import Path

NAMESPACE, VERSION = "mademos", 0


def env_config_dir() -> Path:
    return Path(str(resources.files("mademos.configs") / "envs"))


def registered() -> list[str]:
    """Names of the registered envs (`quadruped_flat`, `humanoid_terrain`, ...); `terrain`
    (any URDF, given as `urdf=`) is always available too."""
    return sorted(p.stem for p in env_config_dir().glob("*.yaml") if not p.stem.startswith("_"))


def env_id(name: str) -> str:
    """The Gymnasium id of env `name`: `mademos/NAME-v0`."""
    return f"{NAMESPACE}/{name}-v{VERSION}"
