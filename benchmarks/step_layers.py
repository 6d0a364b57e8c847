"""Where a single robot's step goes: µs per step of each layer of the PettingZoo env, from
MuJoCo's step up, each timed on its own over the same pre-sampled actions.

    python benchmarks/step_layers.py [--env quadruped_flat] [--steps 4000] [--rounds 3]

Prints one line per layer with its µs per step in each round. Keep the machine otherwise idle.
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable

import numpy as np

from mademos.envs import parallel_env


def per_step_us(step: Callable[[int], object], steps: int) -> float:
    for i in range(200):  # warm up (and compile)
        step(i)
    start = time.perf_counter()
    for i in range(steps):
        step(i)
    return (time.perf_counter() - start) / steps * 1e6


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--env", default="quadruped_flat")
    parser.add_argument("--steps", type=int, default=4000)
    parser.add_argument("--rounds", type=int, default=3)
    args = parser.parse_args()
    env = parallel_env(args.env, seed=0)
    env.reset(seed=0)
    multiagent, batched = env.batched, env.batched.env
    rng = np.random.default_rng(0)
    agent_actions = [
        {a: rng.normal(0.0, 0.3, env.action_space(a).shape) for a in env.possible_agents}
        for _ in range(100)
    ]
    per_agent = [{a: x[None] for a, x in actions.items()} for actions in agent_actions]
    robot = [sum(actions.values())[None] for actions in agent_actions]
    targets = [batched.action_offset + batched.config.control.action_scale * r for r in robot]

    def pettingzoo(i: int) -> None:
        if not env.agents:
            env.reset()
        env.step(agent_actions[i % 100])

    layers = {
        "PettingZoo env": pettingzoo,
        "multi-agent view": lambda i: multiagent.step_robots(per_agent[i % 100]),
        "batched env": lambda i: batched.step(robot[i % 100]),
        "physics (BatchedSim.step)": lambda i: batched.sim.step(targets[i % 100]),
        "task kernel": lambda i: batched._compiled_task(),
    }
    rounds: dict[str, list[float]] = {}
    for _ in range(args.rounds):
        for name, step in layers.items():
            rounds.setdefault(name, []).append(per_step_us(step, args.steps))
    for name, values in rounds.items():
        print(f"{name:28s}", "  ".join(f"{v:6.1f}" for v in values), "µs/step")
    env.close()


if __name__ == "__main__":
    main()
