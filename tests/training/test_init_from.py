"""Starting a run from another run's policy: frozen branches stay bit-identical, reinitialized
ones start afresh, and what cannot be started from is one clear line."""

from __future__ import annotations

import pytest
import torch

from mademos.algos.freezing import branch_entries
from mademos.cli import main
from mademos.loaded_run import load_run
from mademos.training import train_config
from mademos.training.trainer import Trainer
from tests.conftest import FLOAT32

LEGS, ARMS = ["left_leg", "right_leg"], ["left_arm", "right_arm"]


def tuning(source, tmp_path, **init) -> Trainer:
    flags = {"runner.num_envs": 16, "runner.total_steps": 16 * 24 * 2, "runner.progress": False}
    assignments = {**FLOAT32, "init.from_run": str(source), **init}
    config = train_config.resolve(
        "demos", "humanoid_move_box_flat", flags=flags, assignments=assignments
    )
    return Trainer(config, tmp_path / "tuned")


def fine_tuned(source, tmp_path, **init):
    trainer = tuning(source, tmp_path, **init)
    trainer.train()
    trainer.close()
    return load_run(tmp_path / "tuned")


def entries(run, agents):
    return [
        tensor[where].clone() for tensor, where in branch_entries(run.actor_critic.actor, agents)
    ]


def test_frozen_branches_are_bit_identical_and_the_others_train(finished_run, tmp_path):
    source_dir = finished_run("demos", "humanoid_flat")
    source = load_run(source_dir)
    tuned = fine_tuned(source_dir, tmp_path, **{"init.freeze": LEGS, "init.reinit": ARMS})
    for before, after in zip(entries(source, LEGS), entries(tuned, LEGS), strict=True):
        assert torch.equal(before, after)
    pairs = zip(entries(source, ARMS), entries(tuned, ARMS), strict=True)
    moved = [not torch.equal(before, after) for before, after in pairs]
    assert all(moved[:-1])  # every arm layer is new (the mask rows stay ones)
    legs_obs = torch.zeros(source.actor_critic.obs_normalizer.mean.shape[0], dtype=torch.bool)
    for agent in LEGS:
        legs_obs[source.observation_index[agent]] = True
    for stat in ("mean", "var"):
        old = getattr(source.actor_critic.obs_normalizer, stat)
        new = getattr(tuned.actor_critic.obs_normalizer, stat)
        assert torch.equal(old[legs_obs], new[legs_obs]) and not torch.equal(old, new)
    assert tuned.config.init.freeze == LEGS and tuned.config.env.held_object is not None


def test_without_freezing_every_branch_trains_on_from_the_source(finished_run, tmp_path):
    source_dir = finished_run("demos", "humanoid_flat")
    source = load_run(source_dir)
    tuned = fine_tuned(source_dir, tmp_path)
    pairs = zip(entries(source, LEGS), entries(tuned, LEGS), strict=True)
    assert any(not torch.equal(before, after) for before, after in pairs)


def test_reinitialized_branches_start_from_the_std_asked_for(finished_run, tmp_path):
    source_dir = finished_run("demos", "humanoid_flat")
    source_std = load_run(source_dir).actor_critic.actor.log_std.detach().exp()
    trainer = tuning(source_dir, tmp_path, **{"init.reinit": ARMS, "init.reinit_std": 0.1})
    actor = trainer.actor_critic.actor
    arms = torch.zeros(actor.num_motors, dtype=torch.bool)
    for agent in ARMS:
        arms[actor.branch_motor_lists[actor.agents.index(agent)]] = True
    std = actor.log_std.detach().exp()
    assert std[arms].tolist() == pytest.approx([0.1] * int(arms.sum()))
    assert torch.equal(std[~arms], source_std[~arms])
    trainer.close()


@pytest.mark.parametrize(
    ("algo", "extra", "message"),
    [
        ("demos", ["--freeze", "left_wing"], "unknown branches left_wing"),
        ("demos", ["--reinit-std", "0.1"], "needs init.reinit"),
        ("demos", ["--reinit", "left_arm", "--reinit-std", "0"], "must be positive"),
        ("ppo", ["--freeze", "left_leg"], "only branch policies"),
        ("mappo", [], "is a demos run; this run trains mappo"),
    ],
)
def test_what_cannot_start_from_a_run_is_one_line_and_exit_2(
    finished_run, tmp_path, capsys, algo, extra, message
):
    source = (
        finished_run("demos", "humanoid_flat")
        if algo != "ppo"
        else finished_run("ppo", "humanoid_flat")
    )
    args = ["train", "--algo", algo, "--env", "humanoid_move_box_flat", "--init-from", str(source)]
    args += ["--num-envs", "16", "--steps", "384", "--run-dir", str(tmp_path / "r"), *extra]
    assert main(args) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert message in err[-1] and err[-1].startswith("mademos: error:")
    assert not (tmp_path / "r").exists()
