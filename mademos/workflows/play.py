"""`mademos play`: watch a policy walk. A live MuJoCo viewer where a display exists (the
robot stepped in real time; for an env trained with random velocity commands the arrow keys
steer it), otherwise a video file.

Steering keys (envs with `commands.random`): up / down change the forward velocity, left /
right the yaw rate, each by a tenth of its training range and kept inside it; the command then
stays where the keys put it (the env's own resampling is switched off).
"""

from __future__ import annotations

import sys
import threading
import time
from pathlib import Path

import numpy as np

from mademos.defaults import EVAL_SEED
from mademos.envs.commands import Commands
from mademos.envs.rendering import follow_robot
from mademos.envs.sim import FULL
from mademos.errors import MademosError
from mademos.gl_backend import display_available
from mademos.loaded_run import LoadedRun, load_run

# GLFW key codes (mujoco.viewer passes them to key_callback)
UP, DOWN, RIGHT, LEFT = 265, 264, 262, 263
STEPS_PER_RANGE = 10


class Steering:
    """Keyboard velocity commands for robot 0 of `commands` (random commands only)."""

    def __init__(self, commands: Commands):
        self.commands = commands
        c = commands.config
        self.ranges = {0: c.vx_range, 2: c.yaw_range}
        self.values = commands.values[0].copy()

    def key(self, keycode: int) -> None:
        """Moves the command one step for an arrow key; other keys do nothing."""
        column, sign = {UP: (0, 1), DOWN: (0, -1), RIGHT: (2, -1), LEFT: (2, 1)}.get(
            keycode, (None, 0)
        )
        if column is None:
            return
        low, high = self.ranges[column]
        step = (high - low) / STEPS_PER_RANGE
        self.values[column] = float(np.clip(self.values[column] + sign * step, low, high))

    def apply(self) -> None:
        """Holds robot 0's command at the keys' values (after the env's own step)."""
        self.commands.values[0] = self.values


def watch(run: LoadedRun, seed: int = EVAL_SEED, seconds: float | None = None) -> None:
    """Steps one robot with the run's policy in a live viewer, in real time, until the window
    closes (or `seconds` pass)."""
    import mujoco.viewer

    env = run.make_env(1, view="agents", sim={"nthread": 1, "visual_meshes": True})
    robots = env.env
    steering = Steering(robots.commands) if robots.commands.config.random else None
    if steering is not None:
        robots.commands.interval = sys.maxsize  # the keys hold the command
    model, data = robots.model, mujoco.MjData(robots.model)
    threads_before = set(threading.enumerate())
    try:
        obs, _ = env.reset(seed=seed)
        started = time.perf_counter()
        with mujoco.viewer.launch_passive(
            model,
            data,
            key_callback=steering.key if steering else None,
            show_left_ui=False,
            show_right_ui=False,
        ) as viewer:
            with viewer.lock():
                follow_robot(viewer.cam)
            while viewer.is_running() and (
                seconds is None or time.perf_counter() - started < seconds
            ):
                tick = time.perf_counter()
                if steering is not None:
                    steering.apply()
                obs, *_ = env.step(run.policy(obs))
                mujoco.mj_setState(model, data, robots.sim.state[0], FULL)
                mujoco.mj_forward(model, data)
                viewer.sync()
                time.sleep(max(0.0, robots.dt - (time.perf_counter() - tick)))
    finally:
        # leaving the viewer only asks its render thread to stop; an interpreter that exits
        # while that thread still draws crashes inside GLFW
        for thread in set(threading.enumerate()) - threads_before:
            thread.join(timeout=10.0)
        env.close()


def play_target(target: str) -> str:
    """A run directory, `pretrained:NAME`, or a bare NAME of a shipped policy."""
    from mademos import pretrained

    if not Path(target).exists() and target in pretrained.names():
        return pretrained.PREFIX + target
    return target


def default_video(target: str) -> Path:
    """Where a headless play writes: NAME.mp4 in the working folder."""
    return Path(f"{Path(target.removeprefix('pretrained:')).name or 'play'}.mp4")


def play(
    target: str,
    checkpoint: str = "last",
    out: str | Path | None = None,
    seconds: float | None = None,
    seed: int = EVAL_SEED,
) -> Path | None:
    """Shows `target`'s policy in a viewer, or writes a video (to `out`, or without a display
    to `default_video`); returns the video's path, or None after a viewer."""
    from mademos.workflows.video import render_run

    target = play_target(target)
    if out is None and display_available():
        watch(load_run(target, checkpoint), seed, seconds)
        return None
    path = Path(out) if out is not None else default_video(target)
    if seconds is not None and seconds <= 0:
        raise MademosError(f"play: seconds must be > 0, got {seconds}")
    render_run(target, path, checkpoint, seconds=seconds or 10.0, seed=seed)
    return path
