"""Seconds per headless frame of the shipped humanoid on its terrain, by the side of the drawn
heightfield window (docs/BENCHMARKS.md, "Headless frames of the terrain").

    MUJOCO_GL=egl python benchmarks/render_frames.py [--points 161,321,641,0] [--frames 10]

A window of 0 points draws the whole field. Each figure is the median of `--frames` frames
after one warm-up frame, the robot after 2 s of walking.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from mademos.envs.rendering import RobotCamera
from mademos.loaded_run import load_run


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", default="161,321,641,0")
    parser.add_argument("--frames", type=int, default=10)
    args = parser.parse_args()
    run = load_run("pretrained:humanoid_terrain")
    env = run.make_env(1, view="agents")
    obs, _ = env.reset(seed=1)
    for _ in range(round(2.0 / env.env.dt)):
        obs, *_ = env.step(run.policy(obs))
    model, state = env.env.model, env.env.sim.state[0]
    rows, cols = int(model.hfield_nrow[0]), int(model.hfield_ncol[0])
    print(f"heightfield {rows} x {cols} points; {args.frames} frames each after a warm-up\n")
    print("| window (points a side) | seconds a frame |")
    print("|---|---|")
    for points in (int(p) for p in args.points.split(",")):
        camera = RobotCamera(model, window_points=points or 10**9)
        camera.frame(state)
        seconds = []
        for _ in range(args.frames):
            start = time.perf_counter()
            camera.frame(state)
            seconds.append(time.perf_counter() - start)
        camera.close()
        shown = f"{points}" if points else f"the whole field ({rows} x {cols})"
        print(f"| {shown} | {np.median(seconds):.3f} |")
    env.close()


if __name__ == "__main__":
    main()
