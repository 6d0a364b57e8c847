"""Why a run's robots fall: each fall of its deterministic policy's evaluation episodes (the
ones `mademos eval` runs: 64 robots from the curriculum's starting rows, episode k seeded
1 + k) with its time, its cause (`LocomotionEnv.fall_causes`) and the tile it started on.

    python benchmarks/fall_causes.py RUN [--episodes 3] [--no-pushes]

RUN is a run directory or pretrained:NAME. `--no-pushes` turns off the domain
randomization's pushes, to tell the falls they cause from the others.
"""

from __future__ import annotations

import argparse
from collections import Counter

import numpy as np

from mademos.defaults import EVAL_ROBOTS, EVAL_SEED
from mademos.loaded_run import load_run


def starting_tiles(robots, origins: np.ndarray) -> list[str]:
    """'type@row' of the tile each robot started on (its origin [N, 3])."""
    if robots.terrain is None:
        return ["flat"] * len(origins)
    centres = robots.terrain.origins[..., :2]
    tiles = []
    for origin in origins:
        row, col = np.unravel_index(
            np.argmin(np.linalg.norm(centres - origin[:2], axis=-1)), centres.shape[:2]
        )
        tiles.append(f"{robots.config.terrain.types[col]}@{row}")
    return tiles


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("run")
    parser.add_argument("--episodes", type=int, default=3)
    parser.add_argument("--no-pushes", action="store_true")
    args = parser.parse_args()
    run = load_run(args.run)
    overrides = {"domain_rand": {"push_interval_s": 0.0}} if args.no_pushes else {}
    env = run.make_env(EVAL_ROBOTS, view="agents", **overrides)
    robots = env.env
    falls = []  # (time [s], cause, tile)
    for episode in range(args.episodes):
        obs, _ = env.reset(seed=EVAL_SEED + episode)
        tiles = starting_tiles(robots, robots.episode.origins)
        up = np.ones(EVAL_ROBOTS, dtype=bool)
        for step in range(robots.max_episode_steps):
            global_obs, _, terminated, _, info = env.step_robots(run.policy(obs))
            obs = env.split(global_obs)
            fell = terminated & up
            for robot in np.flatnonzero(fell):
                causes = [c for c, holds in info["fall_causes"].items() if holds[robot]]
                falls.append(((step + 1) * robots.dt, "+".join(causes), tiles[robot]))
            up &= ~fell
    env.close()
    total = EVAL_ROBOTS * args.episodes
    print(f"{run.config.env_name}: {len(falls)} of {total} robot-episodes fell")
    for time, cause, tile in sorted(falls):
        print(f"  {time:6.2f} s  {cause:<14} {tile}")
    print("by cause:", dict(Counter(cause for _, cause, _ in falls)))
    print("by tile type:", dict(Counter(tile.split("@")[0] for *_, tile in falls)))


if __name__ == "__main__":
    main()
