"""`mademos render`: a headless video of a run's policy (rendering runs in CI, never skips)."""

from __future__ import annotations

import sys

import numpy as np
import pytest
from PIL import Image

from mademos.cli import main


def test_a_gif_has_the_frames_of_its_length_and_rate(finished_run, tmp_path, capsys):
    out = tmp_path / "walk.gif"
    args = ["render", str(finished_run("demos")), "--out", str(out), "--seconds", "0.4"]
    assert main([*args, "--fps", "25"]) == 0  # 50 Hz control: every second step, 10 frames
    assert "10 frames" in capsys.readouterr().out
    with Image.open(out) as gif:
        assert gif.n_frames == 10
        assert gif.size[0] > 100 and gif.size[1] > 100
        frame = np.asarray(gif.convert("RGB")).reshape(-1, 3)
        assert len(np.unique(frame, axis=0)) > 10  # a picture, not a blank frame


def test_several_robots_are_tiled_and_captioned(finished_run, tmp_path):
    out = tmp_path / "four.gif"
    args = ["render", str(finished_run("demos")), "--out", str(out), "--seconds", "0.04"]
    assert main([*args, "--robots", "4"]) == 0
    with Image.open(out) as gif:
        frame = np.asarray(gif.convert("RGB"))
    assert frame.shape == (960, 1280, 3)  # 2 x 2 cameras of 480 x 640
    caption = frame[2:20, 2:150]  # white text on black, in every tile's corner
    assert (caption.max(axis=2) > 200).any() and (caption.max(axis=2) < 30).mean() > 0.5
    plain = tmp_path / "plain.gif"
    assert main([*args, "--no-overlay", "--out", str(plain)]) == 0


def test_a_broken_motor_can_be_rendered(finished_run, tmp_path):
    out = tmp_path / "stuck.gif"
    broken = ["--malfunction", "stuck", "--motor", "FL_calf_joint", "--level", "0.3"]
    args = ["render", str(finished_run("ppo")), "--out", str(out), "--seconds", "0.1"]
    assert main([*args, *broken]) == 0 and out.stat().st_size > 0


def test_a_task_is_rendered_with_its_object_in_the_hands(finished_run, tmp_path):
    out = tmp_path / "box.gif"
    args = ["render", str(finished_run("demos", "humanoid_flat")), "--out", str(out)]
    assert main([*args, "--seconds", "0.1", "--task", "humanoid_move_box_flat"]) == 0
    with Image.open(out) as gif:
        r, g, b = np.asarray(gif.convert("RGB")).astype(int).transpose(2, 0, 1)
    blue = ((b > r + 60) & (b > g + 20)).sum()  # the box's colour
    assert blue > 200


def test_an_mp4_has_the_frames_of_its_length_and_rate(finished_run, tmp_path, capsys):
    iio = pytest.importorskip("imageio.v3")
    pytest.importorskip("imageio_ffmpeg")
    out = tmp_path / "walk.mp4"
    args = ["render", str(finished_run("demos")), "--out", str(out), "--seconds", "0.4"]
    assert main([*args, "--fps", "25"]) == 0 and "10 frames" in capsys.readouterr().out
    frames = iio.imread(out)
    assert frames.shape[0] == 10 and frames.shape[1:] == (480, 640, 3)


def test_mp4_without_its_encoder_says_what_to_install(finished_run, tmp_path, capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "imageio.v3", None)  # as if imageio were not installed
    monkeypatch.setitem(sys.modules, "imageio", None)
    args = ["render", str(finished_run("ppo")), "--out", str(tmp_path / "a.mp4")]
    assert main(args) == 2
    assert "pip install 'imageio[ffmpeg]'" in capsys.readouterr().err


def test_an_unknown_video_format_is_one_clear_line(finished_run, tmp_path, capsys):
    assert main(["render", str(finished_run("ppo")), "--out", str(tmp_path / "a.avi")]) == 2
    assert "must end in .gif or .mp4" in capsys.readouterr().err


def test_train_with_video_ends_with_a_clip_in_the_run(tmp_path):
    run = tmp_path / "run"
    args = ["train", "--algo", "ppo", "--env", "quadruped_flat", "--num-envs", "4"]
    options = ["--steps", "96", "--run-dir", str(run), "--video", "0.5"]
    assert main([*args, *options, "--set", "runner.progress=false"]) == 0
    with Image.open(run / "plots" / "policy.gif") as gif:
        assert gif.n_frames == 7  # 0.5 s at 12 frames per second (every 4th 50 Hz step)
