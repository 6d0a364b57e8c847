"""`mademos render`: a video of a run's deterministic policy, from MuJoCo's offscreen
renderer with a camera that follows each robot (headless through EGL or OSMesa), on the
checkered ground, with each robot's velocity and command written on it.

GIFs are written with Pillow, mp4 with imageio's ffmpeg plugin (a dependency of mademos).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from mademos.config import merge
from mademos.defaults import EVAL_SEED
from mademos.envs.rendering import RobotCamera
from mademos.errors import MademosError
from mademos.loaded_run import load_run
from mademos.workflows.transfer import composed_for_task, task_overrides

FORMATS = (".gif", ".mp4")


def render_run(
    run_dir: str | Path,
    out: str | Path,
    checkpoint: str = "last",
    seconds: float = 10.0,
    fps: int = 25,
    seed: int = EVAL_SEED,
    task: str | None = None,
    robots: int = 1,
    overlay: bool = True,
    **env_overrides: Any,
) -> int:
    """Renders `seconds` of the policy (a fallen robot starts a new episode) at `fps` frames
    per second into `out` (.gif or .mp4); returns the number of frames. Each of `robots` robots
    gets its own tracking camera, tiled in a grid; `overlay` writes each one's forward
    velocity and command on its picture. With a `task`, the robots carry the task's object,
    their arms driven by the task's controller (`transfer`)."""
    out = Path(out)
    if out.suffix not in FORMATS:
        raise MademosError(f"render: {out} must end in {' or '.join(FORMATS)}")
    if fps < 1 or seconds <= 0 or robots < 1:
        raise MademosError(
            f"render: fps and robots must be >= 1 and seconds > 0, got {fps}, {robots} and "
            f"{seconds}"
        )
    if out.suffix == ".mp4":
        mp4_writer()  # before any rendering: a missing encoder is known now
    run = load_run(run_dir, checkpoint)
    if task is not None:
        env_overrides = merge(env_overrides, task_overrides(task, run))
    drawn = merge(env_overrides, {"sim": {"visual_meshes": True}})  # the URDF's own meshes
    env = run.make_env(robots, view="agents", **drawn)
    policy = run.policy if task is None else composed_for_task(run, env)
    camera = RobotCamera(env.env.model)
    try:
        dt = env.env.dt
        stride = max(1, round(1.0 / (fps * dt)))
        obs, _ = env.reset(seed=seed)
        frames = []
        for step in range(round(seconds / dt)):  # finished robots restart in the same step
            obs, _, _, _, infos = env.step(policy(obs))
            if step % stride == 0:
                info = infos[env.agents[0]]
                pictures = [camera.frame(state) for state in env.env.sim.state]
                if overlay:
                    velocity, target = info["forward_velocity"], info["target_velocity"]
                    pictures = [
                        captioned(p, f"{velocity[i]:+.2f} m/s (command {target[i]:.2f})")
                        for i, p in enumerate(pictures)
                    ]
                frames.append(tiled(pictures))
    finally:
        camera.close()
        env.close()
    write_video(frames, out, round(1.0 / (stride * dt)))
    return len(frames)


def captioned(picture: np.ndarray, text: str) -> np.ndarray:
    """The picture [H, W, 3] with `text` in its top-left corner."""
    from PIL import Image, ImageDraw

    image = Image.fromarray(picture)
    draw = ImageDraw.Draw(image)
    draw.rectangle([0, 0, 8 + 7 * len(text), 22], fill=(0, 0, 0))
    draw.text((5, 5), text, fill=(255, 255, 255))
    return np.asarray(image)


def tiled(pictures: Sequence[np.ndarray]) -> np.ndarray:
    """K pictures [H, W, 3] in a grid of ceil(sqrt K) columns (empty cells black)."""
    columns = math.ceil(math.sqrt(len(pictures)))
    rows = math.ceil(len(pictures) / columns)
    blank = np.zeros_like(pictures[0])
    cells = list(pictures) + [blank] * (rows * columns - len(pictures))
    return np.concatenate(
        [np.concatenate(cells[r * columns : (r + 1) * columns], axis=1) for r in range(rows)]
    )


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
