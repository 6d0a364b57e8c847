"""What runs recorded by earlier versions of mademos hold, turned into what today's reads.
Every change of a run's record or checkpoint that old runs must survive is upgraded here, and
only here: an old run then loads, evaluates and resumes as it trained.

- Configs recorded before they held their env (`env` the env's name, `env_config` its
  overrides): the env is rebuilt from today's registry, with a warning.
- Configs recorded before DEMOS owned its settings (`ppo.demos_lambda`, `ppo.demos_p`,
  `connection_threshold` and `decouple_at`): they move to `demos.*` in a demos run and are
  dropped in any other, where they did nothing.
- Checkpoints written before the collector kept its own state (`obs`, `episodes`).
- Env states saved as one flat dict, before the env had parts, or before the episode kept
  `own_actions` and `reset_next` (zeros then).
- Policies saved while a normalizer's sample count was 0-dim, before it became [1].
"""

from __future__ import annotations

import warnings
from collections.abc import Mapping
from typing import Any

import numpy as np
import torch

from mademos.envs.registry import env_config

# the old key (section, name) -> DemosConfig's field
DEMOS_KEYS = {
    ("ppo", "demos_lambda"): "weight",
    ("ppo", "demos_p"): "p",
    (None, "connection_threshold"): "threshold",
    (None, "decouple_at"): "decouple_at",
}


def upgrade_config(data: Mapping[str, Any], where: str) -> dict[str, Any]:
    """A recorded training config (config.yaml or a checkpoint's `config`) in today's form."""
    data = dict(data)
    if isinstance(data.get("env"), str):
        warnings.warn(
            f"{where} was recorded before runs kept their env's config; its env "
            f"'{data['env']}' is rebuilt from today's registry and may differ from the one it "
            "trained on",
            stacklevel=3,
        )
        name, overrides = data.pop("env"), data.pop("env_config", {}) or {}
        data.update(env_name=name, env=env_config(name, overrides))
    demos = {}
    for (section, key), field in DEMOS_KEYS.items():
        holder = data if section is None else dict(data.get(section) or {})
        if key in holder:
            demos[field] = holder.pop(key)
            if section is not None:
                data[section] = holder
    if demos and data.get("algo") == "demos":
        data["demos"] = {**demos, **(data.get("demos") or {})}
    return data


def upgrade_collector_state(payload: dict[str, Any]) -> dict[str, Any]:
    """The collector's state in a checkpoint."""
    if "collector" in payload or "obs" not in payload:
        return payload["collector"]
    episodes = payload["episodes"]
    return {
        "obs": payload["obs"],
        "episode_returns": episodes["returns"],
        "episode_lengths": episodes["lengths"],
    }


def upgrade_env_state(state: dict[str, Any]) -> dict[str, Any]:
    """A checkpoint's env state (`LocomotionEnv.state_dict`)."""
    state = state if "sim" in state else env_state_from_before_parts(state)
    episode = state["episode"]
    if "own_actions" in episode and "reset_next" in episode:
        return state
    added = {
        "own_actions": np.zeros_like(episode["actions"]),
        "reset_next": np.zeros(len(episode["actions"]), dtype=bool),
    }
    return {**state, "episode": {**added, **episode}}


def env_state_from_before_parts(flat: dict[str, Any]) -> dict[str, Any]:
    """An env state saved as one flat dict (before the env had parts) in today's layout."""
    episode = ("actions", "last_actions", "episode_step", "origins", "obs")
    state = {
        "sim": {"state": flat["sim_state"], "sensordata": flat["sensordata"]},
        "episode": {name: flat[name] for name in episode},
        "commands": {"values": flat["command"]},
        "randomization": {
            "drawn": flat["randomized"],
            "variant": flat["variant"],
            "friction": flat["variant_friction"],
            "mass": flat["variant_mass"],
        },
        "malfunctions": {
            "noise": flat["obs_noise"],
            "stuck": flat["stuck_motors"],
            "angle": flat["stuck_angle"],
        },
        "rng": flat["rng"],
    }
    if "levels" in flat:
        state["curriculum"] = {"levels": flat["levels"]}
    return state


def upgrade_policy_state(policy: dict[str, torch.Tensor]) -> dict[str, torch.Tensor]:
    """A checkpoint's networks and normalizers (`ActorCritic.state_dict`)."""
    return {
        key: value.reshape(1) if key.endswith("normalizer.count") and value.dim() == 0 else value
        for key, value in policy.items()
    }
