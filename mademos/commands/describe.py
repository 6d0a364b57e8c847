"""`mademos describe`: everything mademos derives for a robot, as an env YAML to edit."""

from __future__ import annotations

import argparse

from mademos.commands import arguments


def add(commands: argparse._SubParsersAction) -> None:
    describe = commands.add_parser(
        "describe",
        formatter_class=arguments.DefaultsShown,
        help="print what mademos derives from a robot's URDF (pose, gains, feet, gait, "
        "terminations, branches) as an env YAML to edit and train on",
    )
    describe.add_argument(
        "robot", help="a real robot (go1, g1, b1_z1, ...; the robots extra) or a URDF path"
    )
    describe.add_argument(
        "--flat", action="store_true", help="an env on a plane (default: on the terrain)"
    )
    describe.set_defaults(run=run)


def run(args: argparse.Namespace) -> None:
    """Prints the derived description as an env YAML: `mademos train --env FILE` trains on it,
    and any value edited there wins over the derived one."""
    from pathlib import Path

    import yaml

    from mademos.envs.robot_description import derivation_notes, describe
    from mademos.errors import ConfigError
    from mademos.robot import BUNDLED
    from mademos.robot.catalog import REAL_ROBOTS

    robot = args.robot
    if robot in BUNDLED:
        raise ConfigError(
            f"'{robot}' is a bundled robot: its pose and gait are hand-written, in "
            f"mademos/robot/assets/{robot}.yaml and configs/envs/{robot}_flat.yaml"
        )
    if robot not in REAL_ROBOTS:
        robot = str(Path(robot).resolve())
    described = describe(robot, terrain=not args.flat)
    notes = derivation_notes(robot, terrain=not args.flat)
    header = [
        "Derived by mademos from the robot's URDF (envs/robot_description.py gives each rule).",
        "Save it, edit any value and train on it: mademos train --env THIS_FILE.yaml",
        "",
        *notes,
    ]
    print("\n".join(f"# {line}".rstrip() for line in header))
    print(yaml.safe_dump(described, sort_keys=False), end="")
