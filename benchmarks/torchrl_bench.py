"""Robot-steps/s of the TorchRL env over the batched env against the batched env alone, and
against TorchRL's PettingZooWrapper over one robot (our single-robot PettingZoo env), measured
side by side in one run, random actions (uniform within the action bounds, as TorchRL's random
steps), resets included.

    python benchmarks/torchrl_bench.py [--env humanoid_terrain] [--robots 1024] [--steps 100]

Prints a markdown table for docs/BENCHMARKS.md. Keep the machine otherwise idle.
"""

from __future__ import annotations

import argparse
import time
import warnings
from typing import Any

import numpy as np
import torch

from mademos.envs import make, parallel_env
from mademos.interop.torchrl_env import TorchRLEnv


def batched_rate(env_name: str, robots: int, steps: int) -> float:
    env = make(env_name, num_envs=robots, seed=0)
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    # as TorchRL's random steps: uniform within each motor's bounds
    actions = rng.uniform(env.action_low, env.action_high, size=(steps, *env.action_space.shape))
    start = time.perf_counter()
    for step in range(steps):
        env.step(actions[step])
    elapsed = time.perf_counter() - start
    env.close()
    return robots * steps / elapsed


def torchrl_rate(env_name: str, robots: int, steps: int) -> float:
    env = TorchRLEnv(env_name, num_envs=robots, seed=0)
    env.rollout(2, break_when_any_done=False)  # warm-up
    torch.manual_seed(0)
    start = time.perf_counter()
    env.rollout(steps, break_when_any_done=False)
    elapsed = time.perf_counter() - start
    env.close()
    return robots * steps / elapsed


def mamujoco_ant() -> Any:
    """MaMuJoCo's Ant 4x2 with its step infos dropped: TorchRL's PettingZooWrapper (0.11 and
    0.15) fails on them (`'NoneType' object does not support item assignment`), and without
    them the wrapper does strictly less work, so the rate is an upper bound."""
    from gymnasium_robotics import mamujoco_v1
    from pettingzoo.utils import BaseParallelWrapper

    class WithoutInfos(BaseParallelWrapper):
        def step(self, actions):
            obs, rewards, terminations, truncations, _ = super().step(actions)
            return obs, rewards, terminations, truncations, {a: {} for a in obs}

    return WithoutInfos(mamujoco_v1.parallel_env("Ant", "4x2"))


def pettingzoo_wrapper_rate(env_name: str, steps: int) -> float:
    """TorchRL's PettingZooWrapper over one robot: ours (`parallel_env`), or MaMuJoCo's Ant 4x2
    for `env_name="mamujoco"` (Gymnasium-Robotics)."""
    from torchrl.envs.libs.pettingzoo import PettingZooWrapper

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        single = mamujoco_ant() if env_name == "mamujoco" else parallel_env(env_name, seed=0)
        env = PettingZooWrapper(env=single, categorical_actions=False, seed=0)
        env.rollout(2)
        start = time.perf_counter()
        env.rollout(steps, break_when_any_done=False)
        elapsed = time.perf_counter() - start
    env.close()
    return steps / elapsed


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--env", default="humanoid_terrain")
    parser.add_argument("--robots", type=int, default=1024)
    parser.add_argument("--steps", type=int, default=100)
    args = parser.parse_args()
    torch.set_num_threads(1)  # the simulator's threads do the work; torch only moves data
    batched = batched_rate(args.env, args.robots, args.steps)
    wrapped = torchrl_rate(args.env, args.robots, args.steps)
    single = pettingzoo_wrapper_rate(args.env, args.steps * 10)
    try:
        ant = pettingzoo_wrapper_rate("mamujoco", args.steps * 10)
    except ImportError:
        ant = float("nan")  # Gymnasium-Robotics is not installed
    print(f"{args.env}, random actions, resets included\n")
    print("| env | robots | robot-steps/s | of the batched env |")
    print("|---|---|---|---|")
    print(f"| batched env alone (`make`) | {args.robots} | {batched:,.0f} | 1.00 |")
    print(f"| `TorchRLEnv` | {args.robots} | {wrapped:,.0f} | {wrapped / batched:.2f} |")
    share = single / batched
    print(f"| TorchRL `PettingZooWrapper` over `parallel_env` | 1 | {single:,.0f} | {share:.3f} |")
    print(f"| TorchRL `PettingZooWrapper` over MaMuJoCo Ant 4x2, no infos | 1 | {ant:,.0f} | - |")
    print(
        f"\n`TorchRLEnv` against the wrapper over ours: {wrapped / single:.0f}x; over MaMuJoCo: "
        f"{wrapped / ant:.0f}x"
    )


if __name__ == "__main__":
    main()
