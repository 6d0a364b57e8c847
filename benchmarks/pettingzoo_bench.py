"""Single-robot PettingZoo steps/s, ours against MaMuJoCo (Gymnasium-Robotics), side by side
in one run: the same stepping loop (`mademos.benchmarking.env_steps.parallel_steps_per_s`:
pre-sampled random actions, resets included), the envs taken in turn, each measured ROUNDS
times; the median counts.

    pip install gymnasium-robotics   # MaMuJoCo; not in the extras
    python benchmarks/pettingzoo_bench.py [--seconds 5] [--rounds 3]

Prints a markdown table for docs/BENCHMARKS.md. Keep the machine otherwise idle.
"""

from __future__ import annotations

import argparse
import statistics
import warnings

from gymnasium_robotics import mamujoco_v1

from mademos.benchmarking.env_steps import bench_parallel_env, parallel_steps_per_s

OURS = ("quadruped_flat", "humanoid_flat", "quadruped_arm_flat")
MAMUJOCO = (("Ant", "4x2"), ("Ant", "2x4"))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=5.0)
    parser.add_argument("--rounds", type=int, default=3)
    args = parser.parse_args()
    warnings.simplefilter("ignore")
    rates: dict[str, list[float]] = {}
    for _ in range(args.rounds):
        for name in OURS:
            rates.setdefault(f"`{name}`", []).append(bench_parallel_env(name, args.seconds))
        for scenario, partition in MAMUJOCO:
            env = mamujoco_v1.parallel_env(scenario, partition)
            label = f'MaMuJoCo `"{scenario}", "{partition}"`'
            rates.setdefault(label, []).append(parallel_steps_per_s(env, args.seconds))
    ant = statistics.median(rates['MaMuJoCo `"Ant", "4x2"`'])
    print("| env | steps/s (median) | runs | of MaMuJoCo Ant 4x2 |")
    print("|---|---|---|---|")
    for label, values in rates.items():
        median = statistics.median(values)
        runs = ", ".join(f"{v:,.0f}" for v in values)
        print(f"| {label} | {median:,.0f} | {runs} | {median / ant:.2f} |")


if __name__ == "__main__":
    main()
