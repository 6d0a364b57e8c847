"""What `LocomotionEnv.step` reports besides observations and rewards (N robots, K of them
finished this step, D observation, S privileged state). The collector, evaluation and the
multi-agent and PettingZoo views read it; it is a dict, as Gymnasium's vector envs' infos are.
"""

from __future__ import annotations

from typing import Any, TypedDict

import numpy as np


class EveryStepInfo(TypedDict):
    """The keys of `StepInfo` present in every step."""

    reward_terms: dict[str, np.ndarray]
    forward_velocity: np.ndarray
    target_velocity: np.ndarray
    fell: np.ndarray
    diverged: np.ndarray
    episode_length: np.ndarray


class StepInfo(EveryStepInfo, total=False):
    """One step's info of N robots.

    Keys:
        reward_terms: term name -> [N] its weighted value in this step's reward.
        forward_velocity: [N] base-frame forward velocity [m/s].
        target_velocity: [N] the commanded forward velocity [m/s].
        fell: [N] bool, fallen (tilted, too low or a terminal contact); the episode is
            terminated unless the robot diverged.
        fall_causes: (present only when a robot fell) {"tilted" | "low" | "touched": [N]
            bool}, which of the termination's conditions held (`LocomotionEnv.fall_causes`).
        diverged: [N] bool, the simulation went unstable and the robot was reset; the episode
            is truncated.
        episode_length: [N] control steps of the episode so far (at its end, for finished
            robots).
        done_ids: [K] robots whose episode ended (present only when K > 0); they have already
            been reset.
        final_obs: [N] object array (Gymnasium's convention): a finished robot's last
            observation [D] before the reset, None for the others; `final_observations(info)`
            stacks them [K, D].
        _final_obs: [N] bool, the robots that have a final observation.
        final_state: [K, S] their last privileged state before the reset.
        terrain_level: [N] curriculum row of each robot (envs with a terrain curriculum).
        object_held: [N] bool, the carried object is in the hands (envs with a held object).
        dropped: [N] bool, the grip has given in this episode (not `object_held`).
        spilled: [N] bool, the object has tilted past its spill limit in this episode.
        object_tilt: [N] the object's axis from vertical [rad].
        object_offset: [N] the object's distance from its held position in the base frame [m].
        grip_force: [N] the mean force the hands applied to the object in this step [N].
    """

    fall_causes: dict[str, np.ndarray]
    done_ids: np.ndarray
    final_obs: np.ndarray
    _final_obs: np.ndarray
    final_state: np.ndarray
    terrain_level: np.ndarray
    object_held: np.ndarray
    dropped: np.ndarray
    spilled: np.ndarray
    object_tilt: np.ndarray
    object_offset: np.ndarray
    grip_force: np.ndarray


def final_observations(info: StepInfo) -> np.ndarray:
    """The last observations [K, D] of the robots whose episode ended in the step (in the order
    of `info["done_ids"]`)."""
    return np.stack(list(info["final_obs"][info["done_ids"]]))


def robot_info(info: StepInfo, robot: int = 0) -> dict[str, Any]:
    """One robot's scalars of a step's info (reward terms, velocity, falls), as single-robot
    envs report them."""
    return {
        "reward_terms": {k: v.item(robot) for k, v in info["reward_terms"].items()},
        "forward_velocity": info["forward_velocity"].item(robot),
        "target_velocity": info["target_velocity"].item(robot),
        "fell": bool(info["fell"][robot]),
    }
