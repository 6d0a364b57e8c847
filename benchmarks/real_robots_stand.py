"""Zero actions for 5 s on the derived standing pose, 8 robots of each real robot (the
standing test, as `tests/envs/test_robot_description.py` runs it for go1, g1 and b1_z1): how
many stay up (not terminated, base at >= 80% of its spawn height, upright), the base height at
the end against the spawn height, and the stiffening the standing check needed.

    python benchmarks/real_robots_stand.py [--zero-pose] [NAME|URDF ...]  # default: all real robots

--zero-pose: instead of the derived pose and gains, zero angles (clipped into the limits) and
the bundled robots' kp 40, kd 1, armature 0.01, as a URDF got before anything was derived.
"""

from __future__ import annotations

import sys
import warnings
from pathlib import Path

import numpy as np

from mademos.envs.registry import make
from mademos.envs.robot_description import derivation_notes
from mademos.errors import MademosError
from mademos.robot import Robot
from mademos.robot.catalog import REAL_ROBOTS

ROBOTS, SECONDS = 8, 5.0
PAPER_GAINS = {"kp": 40.0, "kd": 1.0, "armature": 0.01}


def stand(name: str, zero_pose: bool) -> dict:
    overrides = {}
    if zero_pose:
        robot = Robot.resolve(name)
        overrides = {
            "default_angles": {
                m: float(np.clip(0.0, j.lower, j.upper)) for m, j in robot.joints.items()
            },
            "base_height": None,
            "sim": {"motor_gains": {m: PAPER_GAINS for m in robot.motors}},
        }
    env = make("terrain", num_envs=ROBOTS, seed=0, terrain=None, robot=name, **overrides)
    env.reset(seed=0)
    spawn = env.base_height().copy()
    ended = np.zeros(ROBOTS, dtype=bool)
    for _ in range(round(SECONDS / env.dt)):
        _, _, terminated, truncated, _ = env.step(np.zeros((ROBOTS, env.robot.num_motors)))
        ended |= terminated | truncated
    ratio = env.base_height() / spawn
    upright = env.kinematics.base()[1][:, 2, 2] > np.cos(0.3)
    env.close()
    check = next(line for line in derivation_notes(name, terrain=False) if "standing" in line)
    return {
        "robot": name,
        "up": int(np.count_nonzero(~ended & (ratio >= 0.8) & upright)),
        "height": (float(ratio.min()), float(ratio.max())),
        "stiffening": check.split("gains ")[1].split(" times")[0],
    }


def main(arguments: list[str]) -> None:
    zero_pose = "--zero-pose" in arguments
    names = [a for a in arguments if a != "--zero-pose"]
    print("| robot | up after 5 s | base height / spawn | gains x the rule's |")
    print("|---|---|---|---|")
    for name in names or list(REAL_ROBOTS):
        shown = Path(name).name if name.endswith(".urdf") else name
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            try:
                row = stand(name, zero_pose)
            except MademosError as err:  # a URDF mademos refuses: why, in the table
                print(f"| `{shown}` | refused | {str(err).split(': ', 1)[-1]} | |")
                continue
        low, high = row["height"]
        print(f"| `{shown}` | {row['up']}/{ROBOTS} | {low:.0%}-{high:.0%} | {row['stiffening']} |")


if __name__ == "__main__":
    main(sys.argv[1:])
