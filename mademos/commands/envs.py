"""`mademos envs`: the registered envs: robot, ground, branches and the agents' sizes."""

from __future__ import annotations

import argparse

from mademos.commands import arguments


def add(commands: argparse._SubParsersAction) -> None:
    listing = commands.add_parser(
        "envs",
        formatter_class=arguments.DefaultsShown,
        help="list the registered envs and their agents",
    )
    arguments.add_json_argument(listing)
    listing.set_defaults(run=run)


def run(args: argparse.Namespace) -> None:
    """Lists the registered envs: robot, ground, branches and the agents' sizes."""
    arguments.print_result(args, env_rows(), _table)


def env_rows() -> list[dict]:
    """One row per registered env: robot, terrain or not, motors, global observation size,
    target velocity, held object, and each branch's observation and motor counts (the docs'
    envs page is drawn from these too)."""
    from mademos.envs.observations import ObservationLayout
    from mademos.envs.registry import env_config, load_env_dict, registered
    from mademos.errors import ConfigError
    from mademos.robot import Robot
    from mademos.robot.catalog import INSTALL_HINT, REAL_ROBOTS

    rows = []
    for name in registered():
        try:
            config = env_config(name)
        except ConfigError:
            robot = load_env_dict(name).get("robot")
            if robot not in REAL_ROBOTS:
                raise
            # a real robot's env without the robots extra: listed, with how to get it
            rows.append({"env": name, "robot": robot, "needs": INSTALL_HINT})
            continue
        robot = Robot.resolve(config.robot, branches=config.branches, feet=config.feet)
        layout = ObservationLayout(
            robot.motors, robot.branches, config.commands.random, config.last_action != "none"
        )
        rows.append(
            {
                "env": name,
                "robot": config.robot,
                "terrain": config.terrain is not None,
                "motors": robot.num_motors,
                "global_obs": layout.global_dim,
                "target_velocity": config.commands.forward_velocity,
                "held_object": None if config.held_object is None else config.held_object.name,
                "branches": {
                    branch: {"obs": len(layout.branch_index[branch]), "motors": len(joints)}
                    for branch, joints in robot.branches.items()
                },
            }
        )
    return rows


def _table(rows: list[dict]) -> str:
    lines = [
        f"{'env':<24} {'robot':<14} {'ground':<8} {'motors':>6} {'obs':>4}  branches (obs/motors)"
    ]
    for row in rows:
        if "needs" in row:
            lines.append(f"{row['env']:<24} {row['robot']:<14} ({row['needs']})")
            continue
        branches = ", ".join(f"{b} {s['obs']}/{s['motors']}" for b, s in row["branches"].items())
        ground = "terrain" if row["terrain"] else "flat"
        lines.append(
            f"{row['env']:<24} {row['robot']:<14} {ground:<8} {row['motors']:>6} "
            f"{row['global_obs']:>4}  {branches}"
        )
    lines += ["", "terrain: any URDF on the default terrain env (mademos train --urdf PATH)"]
    return "\n".join(lines)
