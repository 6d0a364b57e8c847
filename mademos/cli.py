"""The `mademos` command. Every bad input ends with one message on stderr and exit status 2."""

from __future__ import annotations

import argparse
import json
import sys
import warnings
from collections.abc import Sequence

from mademos import envs
from mademos.errors import MademosError
from mademos.robot import Robot

EXIT_BAD_INPUT = 2


def branches_command(args: argparse.Namespace) -> None:
    """Prints a robot's kinematic tree and its branches (or JSON with --json)."""
    robot = Robot.resolve(args.robot)
    if args.json:
        print(
            json.dumps(
                {
                    "robot": robot.name,
                    "motors": list(robot.motors),
                    "branches": {name: list(joints) for name, joints in robot.branches.items()},
                },
                indent=2,
            )
        )
        return
    counts = f"{robot.num_motors} motors, {len(robot.branches)} branches"
    print(f"robot {robot.name}: {counts} ({robot.path})")
    print("\nkinematic tree:")
    for line in robot.tree_lines():
        print("  " + line)
    width = max(len(name) for name in robot.branches)
    print("\nbranches:")
    for name, joints in robot.branches.items():
        print(f"  {name:<{width}}  {len(joints):>2}  {', '.join(joints)}")


def bench_command(args: argparse.Namespace) -> None:
    """Prints raw physics vs env step throughput per env and batch size."""
    from mademos import bench

    for name in args.envs:
        envs.registry.load_env_dict(name)  # fail on an unknown env before measuring anything
    if args.pettingzoo:
        rates = {name: bench.bench_parallel_env(name, args.seconds) for name in args.envs}
        if args.json:
            print(json.dumps([{"env": n, "parallel_env_steps_per_s": r} for n, r in rates.items()]))
        else:
            for name, rate in rates.items():
                print(f"{name:<22} single-robot PettingZoo env: {rate:,.0f} steps/s")
        return
    results = bench.run(args.envs, args.num_envs, args.threads, args.seconds)
    if args.json:
        print(json.dumps([r.as_dict() for r in results], indent=2))
    else:
        print(bench.format_table(results))


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="mademos", description=__doc__)
    commands = parser.add_subparsers(dest="command", required=True)
    branches = commands.add_parser("branches", help="show a robot's kinematic tree and branches")
    branches.add_argument(
        "robot", help="a bundled robot (quadruped, humanoid, quadruped_arm) or a URDF path"
    )
    branches.add_argument("--json", action="store_true", help="print JSON instead of a table")
    branches.set_defaults(run=branches_command)

    from mademos.bench import DEFAULT_ENVS, DEFAULT_SIZES

    bench = commands.add_parser("bench", help="measure raw physics vs env step throughput")
    bench.add_argument("--envs", nargs="+", default=list(DEFAULT_ENVS), help="registered env names")
    bench.add_argument("--num-envs", nargs="+", type=positive_int, default=list(DEFAULT_SIZES))
    bench.add_argument("--threads", type=positive_int, default=2, help="physics worker threads")
    bench.add_argument("--seconds", type=float, default=3.0, help="measuring time per figure")
    bench.add_argument(
        "--json", action="store_true", help="print JSON, one object per env and size"
    )
    bench.add_argument(
        "--pettingzoo", action="store_true", help="measure the single-robot PettingZoo env instead"
    )
    bench.set_defaults(run=bench_command)
    return parser


def positive_int(text: str) -> int:
    value = int(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected a positive integer, got {text}")
    return value


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("default")
            args.run(args)
    except MademosError as err:
        print(f"mademos: error: {err}", file=sys.stderr)
        return EXIT_BAD_INPUT
    return 0


if __name__ == "__main__":
    sys.exit(main())
