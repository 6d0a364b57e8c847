"""`mademos branches`: a robot's kinematic tree and its branches."""

from __future__ import annotations

import argparse
import json

from mademos.commands import arguments


def add(commands: argparse._SubParsersAction) -> None:
    branches = commands.add_parser(
        "branches",
        formatter_class=arguments.DefaultsShown,
        help="show a robot's kinematic tree and branches",
    )
    branches.add_argument(
        "robot", help="a bundled robot (quadruped, humanoid, quadruped_arm) or a URDF path"
    )
    branches.add_argument("--json", action="store_true", help="print JSON instead of a table")
    branches.set_defaults(run=run)


def run(args: argparse.Namespace) -> None:
    """Prints a robot's kinematic tree and its branches (or JSON with --json)."""
    from mademos.robot import Robot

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
