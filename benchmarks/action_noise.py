"""What the first policy's action noise does to a robot: the clipped reward it leaves (as a
share of the positive terms), and each joint's natural frequency times the control period
(omega T, with the inertia the joint's torque meets in the standing pose), the figures behind
RESULTS' "G1 does not yet learn to stand on its derived defaults".

    python benchmarks/action_noise.py [--scales 0.25,0.167,0.111] ENV [ENV ...]

ENV: flat envs (humanoid_flat, quadruped_flat, go1_flat, g1_flat, b1_z1_flat, ...). 64 robots,
60 control steps of actions drawn from N(0, 1), seed 0.
"""

from __future__ import annotations

import argparse
import warnings

import numpy as np

from mademos.envs.builder import BuilderConfig, build_spec
from mademos.envs.motor_gains import motor_loads
from mademos.envs.registry import env_config, make
from mademos.envs.robot_description import median_omega_t
from mademos.envs.standing_pose import derive_standing_pose
from mademos.robot import BUNDLED, Robot

ROBOTS, STEPS = 64, 60


def reward_under_noise(env_name: str, scale: float) -> tuple[float, float, float]:
    """(clipped reward, positive terms, negative terms) a step, means over robots and steps."""
    env = make(env_name, num_envs=ROBOTS, seed=0, control={"action_scale": scale})
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    scales = env.config.rewards.scales
    sums = np.zeros(3)
    for _ in range(STEPS):
        _, reward, _, _, info = env.step(rng.normal(0.0, 1.0, (ROBOTS, env.robot.num_motors)))
        terms = info["reward_terms"]
        positive = sum(v for k, v in terms.items() if scales[k] > 0)
        negative = sum(v for k, v in terms.items() if scales[k] < 0)
        sums += [reward.mean(), positive.mean(), negative.mean()]
    env.close()
    return tuple(sums / STEPS)


def omega_t(env_name: str) -> float:
    """The median over motors of sqrt(kp / I) x the control period, I the inertia a motor's
    torque meets in the standing pose (the action scale's rule, `median_omega_t`)."""
    config = env_config(env_name)
    robot = Robot.resolve(config.robot, branches=config.branches)
    model = build_spec(robot, BuilderConfig(armature=0.0)).compile()
    angles = dict(zip(robot.motors, Robot.resolve(config.robot).default_pose, strict=True))
    pose = derive_standing_pose(
        model, robot, feet=config.feet, angles=angles if config.robot in BUNDLED else None
    )
    gains = {m: config.sim.gains(m)[::2] for m in robot.motors}  # (kp, armature)
    return median_omega_t(motor_loads(model, robot, pose), gains, config.dt)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("envs", nargs="+")
    parser.add_argument("--scales", default="0.25,0.167,0.111")
    args = parser.parse_args()
    scales = [float(s) for s in args.scales.split(",")]
    print("| env | omega T (median) | " + " | ".join(f"share at {s}" for s in scales) + " |")
    print("|---|---|" + "---|" * len(scales))
    for name in args.envs:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            w = omega_t(name)
            shares = []
            for scale in scales:
                clipped, positive, _ = reward_under_noise(name, scale)
                shares.append(f"{clipped / positive:.2f}")
        print(f"| `{name}` | {w:.2f} | {' | '.join(shares)} |")


if __name__ == "__main__":
    main()
