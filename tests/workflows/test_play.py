"""`mademos play`: a video without a display, a live viewer with one, steering by keys."""

from __future__ import annotations

import contextlib
import os
import shutil
import subprocess
import sys

import mujoco.viewer
import numpy as np
import pytest

from mademos.cli import main
from mademos.envs.commands import Commands
from mademos.envs.config import CommandConfig
from mademos.loaded_run import load_run
from mademos.workflows import play


def test_without_a_display_play_writes_a_video_and_says_where(
    finished_run, tmp_path, monkeypatch, capsys
):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    monkeypatch.chdir(tmp_path)
    assert main(["play", str(finished_run("ppo")), "--seconds", "0.2"]) == 0
    out = capsys.readouterr().out
    written = tmp_path / play.default_video(str(finished_run("ppo"))).name
    assert written.is_file() and written.stat().st_size > 0 and str(written) in out
    assert main(["play", str(finished_run("ppo")), "--out", "walk.gif", "--seconds", "0.1"]) == 0
    assert (tmp_path / "walk.gif").is_file()


class FakeViewer:
    """mujoco.viewer's passive handle: open for `frames` syncs."""

    def __init__(self, frames):
        self.frames, self.synced = frames, 0

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        return False

    def is_running(self):
        return self.synced < self.frames

    def sync(self):
        self.synced += 1

    def lock(self):
        return contextlib.nullcontext()


def test_with_a_display_play_steps_the_robot_in_a_viewer(finished_run, monkeypatch):
    monkeypatch.setattr(play, "display_available", lambda: True)
    viewer = FakeViewer(frames=5)
    viewer.cam = mujoco.MjvCamera()
    opened = {}

    def launch_passive(model, data, key_callback=None, **shown):
        opened["model"], opened["data"] = model, data
        return viewer

    monkeypatch.setattr(mujoco.viewer, "launch_passive", launch_passive)
    monkeypatch.setattr(play.time, "sleep", lambda seconds: None)
    assert play.play(str(finished_run("ppo"))) is None
    assert viewer.synced == 5 and opened["data"].time > 0  # the viewer's data follows the robot
    assert viewer.cam.type == mujoco.mjtCamera.mjCAMERA_TRACKING and viewer.cam.trackbodyid == 1


@pytest.fixture
def x_display():
    """A virtual X display (Xvfb, which CI installs) for as long as a test runs."""
    if shutil.which("Xvfb") is None:
        pytest.skip("Xvfb is not installed (.ci/run installs it)")
    read, write = os.pipe()
    server = subprocess.Popen(
        ["Xvfb", "-displayfd", str(write), "-screen", "0", "1024x768x24"],
        pass_fds=(write,),
        stderr=subprocess.DEVNULL,
    )
    os.close(write)
    with os.fdopen(read) as number:
        display = f":{number.readline().strip()}"
    try:
        yield display
    finally:
        server.terminate()
        server.wait(timeout=10)


def test_on_a_real_display_play_opens_the_viewer_and_exits_cleanly(x_display):
    # the README's first command, in a separate process: the viewer's render thread outliving
    # the interpreter ended it with a segmentation fault in GLFW (every time with the shipped
    # humanoid), which would take pytest with it
    environ = {**os.environ, "DISPLAY": x_display}
    environ.pop("MUJOCO_GL", None)
    done = subprocess.run(
        [sys.executable, "-m", "mademos", "play", "humanoid_terrain", "--seconds", "1"],
        env=environ,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert done.returncode == 0, done.stderr[-2000:]
    assert "wrote" not in done.stdout  # a window, not a video


def test_a_display_that_does_not_open_gets_a_video(finished_run, tmp_path):
    environ = {**os.environ, "DISPLAY": ":987"}  # no server there: a stale ssh DISPLAY
    environ.pop("MUJOCO_GL", None)
    done = subprocess.run(
        [sys.executable, "-m", "mademos", "play", str(finished_run("ppo")), "--seconds", "0.2"],
        env=environ,
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert done.returncode == 0, done.stderr[-2000:]
    assert "wrote" in done.stdout and list(tmp_path.glob("*.mp4"))


def test_arrow_keys_steer_within_the_training_ranges():
    config = CommandConfig(random=True, vx_range=(0.0, 1.0), yaw_range=(-0.5, 0.5))
    commands = Commands(config, 1, 0.02)
    steering = play.Steering(commands)
    for _ in range(3):
        steering.key(play.UP)
    steering.key(play.LEFT)
    steering.key(ord("A"))  # not a steering key
    steering.apply()
    np.testing.assert_allclose(commands.values[0], [0.3, 0.0, 0.1])
    for _ in range(20):
        steering.key(play.DOWN)
        steering.key(play.RIGHT)
    steering.apply()
    np.testing.assert_allclose(commands.values[0], [0.0, 0.0, -0.5])


def test_a_bare_name_means_the_shipped_policy(monkeypatch):
    monkeypatch.setattr("mademos.pretrained.names", lambda: ["humanoid_terrain"])
    assert play.play_target("humanoid_terrain") == "pretrained:humanoid_terrain"
    assert play.play_target("runs/x") == "runs/x"
    with pytest.raises(Exception, match="not a mademos run directory"):
        load_run(play.play_target("nothing_here"))
