"""Shipped policies: `pretrained:NAME` loads like a run, commands take it, writing commands work
on a copy in the cache, and a bad name says what ships."""

from __future__ import annotations

import json

import numpy as np
import pytest
import torch

from mademos import MademosError, pretrained
from mademos.cli import main
from mademos.loaded_run import load_run
from mademos.workflows.shipping import ship


@pytest.fixture
def shipped(finished_run, tmp_path, monkeypatch):
    """A policy shipped from the demos fixture run into a package folder of the test's own."""
    folder = tmp_path / "package"
    monkeypatch.setattr(pretrained, "FOLDER", folder)
    monkeypatch.setenv("MADEMOS_CACHE", str(tmp_path / "cache"))
    record = ship(finished_run("demos"), "tiny", into=folder, command="mademos train ...")
    return folder / "tiny", record


def test_a_shipped_policy_acts_as_its_run_within_the_tolerance(shipped, finished_run):
    folder, record = shipped
    assert record["storage"] == "float16" and record["float16_max_action_difference"] <= 1e-3
    made = json.loads((folder / "made.json").read_text())
    source = finished_run("demos")
    assert made["command"] == "mademos train ..." and "source" not in made  # no machine's path
    assert made["commit"] == load_run(source).config.record.git_commit
    shipped_size = (folder / "checkpoints" / "last.pt").stat().st_size
    assert shipped_size < (source / "checkpoints" / "last.pt").stat().st_size / 4
    original, loaded = load_run(source), load_run("pretrained:tiny")
    assert loaded.checkpoint == original.checkpoint
    env = original.make_env(8, view="robots")
    obs, _ = env.reset(seed=5)
    env.close()
    np.testing.assert_allclose(loaded.policy(obs), original.policy(obs), atol=1e-3)
    assert pretrained.names() == ["tiny"]


def test_above_the_tolerance_the_run_ships_exactly_in_float32(finished_run, tmp_path, monkeypatch):
    monkeypatch.setattr("mademos.workflows.shipping.ACTION_TOLERANCE", 0.0)
    record = ship(finished_run("ppo"), "exact", into=tmp_path)
    assert record["storage"] == "float32" and record["float16_max_action_difference"] > 0
    original = load_run(finished_run("ppo")).actor_critic.state_dict()
    monkeypatch.setattr(pretrained, "FOLDER", tmp_path)
    monkeypatch.setenv("MADEMOS_CACHE", str(tmp_path / "cache"))
    shipped = load_run("pretrained:exact").actor_critic.state_dict()
    assert all(torch.equal(original[k], shipped[k]) for k in original)


def test_commands_take_it_and_a_bad_name_lists_what_ships(shipped, capsys):
    assert main(["eval", "pretrained:tiny", "--num-envs", "2", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["algo"] == "demos"
    with pytest.raises(SystemExit) as exited:  # argparse's own error, as for any bad argument
        main(["eval", "pretrained:nope"])
    assert exited.value.code == 2
    err = capsys.readouterr().err
    assert "pretrained:nope: no such pretrained policy; shipped: pretrained:tiny" in err
    with pytest.raises(MademosError, match="shipped: pretrained:tiny"):
        load_run("pretrained:nope")


def test_decoupling_writes_into_the_cached_copy_not_the_package(shipped, tmp_path):
    folder, _ = shipped
    assert main(["decouple", "pretrained:tiny", "--num-envs", "2", "--steps", "3"]) == 0
    assert not (folder / "checkpoints" / "decoupled.pt").exists()
    copy = pretrained.run_dir("pretrained:tiny")
    assert (
        copy.is_relative_to(tmp_path / "cache")
        and (copy / "checkpoints" / "decoupled.pt").is_file()
    )
    assert load_run("pretrained:tiny", "decoupled").decoupling is not None


def test_its_record_is_the_packages_even_after_the_weights_were_cached(shipped):
    folder, record = shipped
    pretrained.run_dir("pretrained:tiny")  # the cached copy, keyed by the weights
    (folder / pretrained.MADE).write_text(json.dumps({**record, "evaluated": "new"}))
    assert pretrained.made("pretrained:tiny")["evaluated"] == "new"
    with pytest.raises(MademosError, match="shipped: pretrained:tiny"):
        pretrained.made("pretrained:nope")


def test_the_terrain_envs_ship_a_policy():
    terrain = {"humanoid_terrain", "quadruped_terrain", "quadruped_arm_terrain"}
    real = {"go1_terrain", "g1_terrain", "b1_z1_terrain"}  # the paper's three kinds, real ones
    assert terrain | real <= set(pretrained.names())


@pytest.mark.parametrize("name", pretrained.names())
def test_each_shipped_policy_walks_as_its_record_says(name):
    record = pretrained.made(f"pretrained:{name}")
    assert record["env_steps"] > 0 and record["command"].startswith("mademos train")
    assert "evaluated" in record and "cost" in record
    from mademos.workflows.evaluation import evaluate

    run = load_run(f"pretrained:{name}")
    assert run.config.env_name == name
    measured = evaluate(run, num_envs=16, seconds=10.0)
    assert measured["forward_velocity"] >= 0.9 * measured["target_velocity"]
    assert measured["survival_rate"] >= 15 / 16


def test_play_writes_the_shipped_humanoid_headless(tmp_path, monkeypatch, capsys):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    monkeypatch.setenv("MADEMOS_CACHE", str(tmp_path / "cache"))
    out = tmp_path / "walk.mp4"
    assert main(["play", "humanoid_terrain", "--out", str(out), "--seconds", "0.5"]) == 0
    assert out.stat().st_size > 0 and str(out) in capsys.readouterr().out


def test_the_shipped_policies_name_their_command_and_commit_not_a_path():
    for made in sorted(pretrained.FOLDER.glob("*/made.json")):
        record = json.loads(made.read_text())
        assert record["command"].startswith("mademos train") and len(record["commit"]) >= 40
        assert "/work" not in made.read_text() and "session" not in made.read_text()
