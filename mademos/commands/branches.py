"""`mademos branches`: a robot's kinematic tree and its branches."""

from __future__ import annotations

import argparse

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
    arguments.add_json_argument(branches)
    branches.set_defaults(run=run)


def run(args: argparse.Namespace) -> None:
    """Prints a robot's kinematic tree and its branches (or JSON with --json)."""
    from mademos.robot import Robot

    robot = Robot.resolve(args.robot)
    record = {
        "robot": robot.name,
        "motors": list(robot.motors),
        "branches": {name: list(joints) for name, joints in robot.branches.items()},
    }
    arguments.print_result(args, record, lambda _: _tree_and_branches(robot))


def _tree_and_branches(robot) -> str:
    counts = f"{robot.num_motors} motors, {len(robot.branches)} branches"
    lines = [f"robot {robot.name}: {counts} ({robot.path})", "", "kinematic tree:"]
    lines += ["  " + line for line in robot.tree_lines()]
    width = max(len(name) for name in robot.branches)
    lines += ["", "branches:"]
    lines += [
        f"  {name:<{width}}  {len(joints):>2}  {', '.join(joints)}"
        for name, joints in robot.branches.items()
    ]
    return "\n".join(lines)
