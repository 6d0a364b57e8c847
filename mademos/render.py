"""`mademos render`: a video of a run's deterministic policy on one robot, from MuJoCo's
offscreen renderer with a camera that follows the robot (headless through EGL or OSMesa).

GIFs are written with Pillow; mp4 needs imageio with its ffmpeg plugin (`pip install
'imageio[ffmpeg]'`, part of the `[interop]` extra).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from mademos.config import merge
from mademos.errors import MademosError
from mademos.run import load_run
from mademos.transfer import composed_for_task, task_overrides

FORMATS = (".gif", ".mp4")


def render_run(
    run_dir: str | Path,
    out: str | Path,
    checkpoint: str = "last",
    seconds: float = 10.0,
    fps: int = 25,
    seed: int = 1,
    task: str | None = None,
    **env_overrides: Any,
) -> int:
    """Renders `seconds` of the policy (a fallen robot starts a new episode) at `fps` frames
    per second into `out` (.gif or .mp4); returns the number of frames. With a `task`, the
    robot carries the task's object, its arms driven by the task's controller (`transfer`)."""
    out = Path(out)
    if out.suffix not in FORMATS:
        raise MademosError(f"render: {out} must end in {' or '.join(FORMATS)}")
    if fps < 1 or seconds <= 0:
        raise MademosError(f"render: fps must be >= 1 and seconds > 0, got {fps} and {seconds}")
    if out.suffix == ".mp4":
        mp4_writer()  # before any rendering: a missing encoder is known now
    run = load_run(run_dir, checkpoint)
    if task is not None:
        env_overrides = merge(env_overrides, task_overrides(task, run))
    env = run.parallel_env(render_mode="rgb_array", **env_overrides)
    policy = run.policy if task is None else composed_for_task(run, env.batched)
    try:
        dt = env.batched.env.dt
        stride = max(1, round(1.0 / (fps * dt)))
        obs, _ = env.reset(seed=seed)
        frames = []
        for step in range(round(seconds / dt)):
            if not env.agents:  # the episode ended: go on with a new one
                obs, _ = env.reset()
            obs, *_ = env.step(policy(obs))
            if step % stride == 0:
                frames.append(env.render())
    finally:
        env.close()
    write_video(frames, out, round(1.0 / (stride * dt)))
    return len(frames)


def write_video(frames: Sequence[np.ndarray], out: Path, fps: int) -> None:
    """Frames [H, W, 3] uint8 as a GIF (Pillow) or an mp4 (imageio's ffmpeg)."""
    out.parent.mkdir(parents=True, exist_ok=True)
    if out.suffix == ".gif":
        from PIL import Image

        images = [Image.fromarray(frame) for frame in frames]
        images[0].save(out, save_all=True, append_images=images[1:], duration=1000 / fps, loop=0)
        return
    mp4_writer().imwrite(out, np.stack(frames), fps=fps)


def mp4_writer() -> Any:
    """imageio's v3 API, or a MademosError saying what to install."""
    try:
        import imageio.v3 as iio
    except ImportError:
        raise MademosError(
            "render: mp4 needs imageio with ffmpeg (pip install 'imageio[ffmpeg]'); or write a .gif"
        ) from None
    return iio
