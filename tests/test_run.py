"""Loading a finished run (mademos.run): its actor, its env views, the policies it exports,
and evaluation."""

from __future__ import annotations

import json

import numpy as np
import pytest
import torch

from mademos import MademosError
from mademos.cli import main
from mademos.envs.locomotion import LocomotionEnv
from mademos.run import evaluate, load_run
from mademos.training import train_config
from mademos.training.trainer import Trainer
from tests.conftest import FLOAT32
from tests.training.runs import config


def test_load_run_gives_the_trained_actor_and_honours_each_mask_entry(tmp_path):
    trainer = Trainer(config("demos", iterations=1), tmp_path / "run")
    trainer.train()
    trainer.close()
    loaded = load_run(tmp_path / "run")
    assert loaded.config == trainer.config
    assert loaded.checkpoint == {"iteration": 1, "env_steps": 384}
    env = loaded.make_env(3, view="robots")
    obs, _ = env.reset(seed=0)
    env.close()
    merged = torch.as_tensor(obs)
    with torch.no_grad():
        normalized = trainer.actor_critic.obs_normalizer(merged)
        expected = trainer.actor_critic.actor(normalized).numpy()
        outputs = trainer.actor_critic.actor.branch_outputs(normalized).numpy()  # [3, branches, 12]
    actions = loaded.policy(obs)
    np.testing.assert_allclose(actions, expected, rtol=1e-6, atol=1e-6)
    loaded.actor_critic.actor.mask[1, 5] = 0.0  # cut branch 1's output to motor 5
    cut = loaded.policy(obs)
    np.testing.assert_allclose(actions[:, 5] - cut[:, 5], outputs[:, 1, 5], rtol=1e-5, atol=1e-6)
    others = np.arange(12) != 5
    np.testing.assert_array_equal(cut[:, others], actions[:, others])


def test_evaluating_a_flat_run_on_a_terrain_row_fails_clearly(finished_run, capsys):
    run = finished_run("ppo")
    with pytest.raises(MademosError, match="env 'quadruped_flat': terrain_level needs"):
        evaluate(load_run(run), num_envs=2, seconds=0.1, terrain_level=1)
    assert main(["eval", str(run), "--num-envs", "2", "--terrain-level", "1"]) == 2
    assert "terrain curriculum" in capsys.readouterr().err


def test_exported_agent_policy_uses_only_its_own_observation(finished_run):
    run = finished_run("mappo")
    loaded = load_run(run)
    policy = loaded.agent_policy()
    env = loaded.make_env(2)
    obs, _ = env.reset(seed=0)
    joint = loaded.policy(obs)
    for agent in env.agents:
        action = policy(agent, obs[agent][0])
        assert action.shape == (3,)
        np.testing.assert_allclose(action, joint[agent][0], atol=1e-5)
    with pytest.raises(ValueError, match="unknown agent"):
        policy("tail", obs["FL_leg"][0])
    env.close()


@pytest.mark.parametrize("algo", ["demos", "ppo", "mappo"])
def test_the_policy_answers_each_env_view_in_its_own_form(algo, finished_run):
    run = load_run(finished_run(algo))
    agents_env, robots_env = run.make_env(3), run.make_env(3, view="robots")
    single = run.parallel_env()
    obs, _ = agents_env.reset(seed=0)
    global_obs, _ = robots_env.reset(seed=0)
    one, _ = single.reset(seed=0)
    actions = run.policy(obs)
    assert {a: v.shape for a, v in actions.items()} == {
        a: (3, agents_env.action_space(a).shape[0]) for a in agents_env.agents
    }
    robot_actions = run.policy(global_obs)
    np.testing.assert_allclose(
        agents_env.actions.combine(actions, 3), robot_actions, rtol=1e-5, atol=1e-6
    )
    single_actions = run.policy(one)
    assert all(single_actions[a].shape == single.action_space(a).shape for a in single.agents)
    single.step(single_actions)
    agents_env.step(actions)
    robots_env.step(robot_actions)
    with pytest.raises(ValueError, match="one observation per agent"):
        run.policy({"FL_leg": obs["FL_leg"]})
    with pytest.raises(ValueError, match=r"global observations of shape \[N, 41\]"):
        run.policy(global_obs[:, :5])
    with pytest.raises(ValueError, match="view must be"):
        run.make_env(1, view="robot")
    for env in (agents_env, robots_env, single):
        env.close()


def test_wrong_action_types_are_one_clear_error(finished_run):
    run = load_run(finished_run("demos"))
    agents_env, robots_env, single = run.make_env(2), run.make_env(2, "robots"), run.parallel_env()
    agents_env.reset(seed=0)
    robots_env.reset(seed=0)
    single.reset(seed=0)
    with pytest.raises(TypeError, match="the multi-agent env takes a dict of actions"):
        agents_env.step(np.zeros((2, 12)))
    with pytest.raises(TypeError, match=r"takes robot actions as one array of shape \(2, 12\)"):
        robots_env.step({"FL_leg": np.zeros((2, 12))})
    with pytest.raises(TypeError, match="step takes a dict of actions, one per agent"):
        single.step(np.zeros(12))
    for env in (agents_env, robots_env, single):
        env.close()


def test_eval_reports_the_chosen_checkpoint_as_json(finished_run, capsys):
    run = finished_run("ppo")
    assert main(["eval", str(run), "--checkpoint", "0", "--num-envs", "2", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["iteration"] == 0 and report["env_steps"] == 0
    assert report["env"] == "quadruped_flat" and report["num_envs"] == 2 and report["seed"] == 1
    assert 0.0 <= report["survival_rate"] <= 1.0 and report["target_velocity"] == 0.6
    assert main(["eval", str(run), "--checkpoint", "7", "--num-envs", "2"]) == 2
    assert "iter_000007.pt: no such checkpoint" in capsys.readouterr().err
    assert main(["eval", str(run.parent / "missing")]) == 2
    assert "not a mademos run directory" in capsys.readouterr().err


def test_eval_on_a_terrain_row_starts_every_robot_there(tmp_path, capsys, monkeypatch):
    cfg = train_config.resolve(
        "ppo",
        "quadruped_terrain",
        flags={"runner.num_envs": 4, "runner.total_steps": 96, "runner.progress": False},
        assignments=FLOAT32,
    )
    trainer = Trainer(cfg, tmp_path / "run")
    trainer.train()
    trainer.close()
    levels = []
    reset = LocomotionEnv.reset

    def recording_reset(env, seed=None, options=None):
        result = reset(env, seed=seed, options=options)
        levels.append(env.curriculum.levels.copy())
        return result

    monkeypatch.setattr(LocomotionEnv, "reset", recording_reset)
    args = ["eval", str(tmp_path / "run"), "--num-envs", "3", "--json", "--terrain-level"]
    assert main([*args, "4"]) == 0
    assert json.loads(capsys.readouterr().out)["terrain_level"] == 4
    np.testing.assert_array_equal(levels[-1], 4)
    assert main([*args, "99"]) == 2
    assert "terrain_level must be in 0..9, got 99" in capsys.readouterr().err


def test_evaluation_over_episodes_with_a_broken_motor(finished_run):
    run = load_run(finished_run("demos"))
    stuck = [{"kind": "stuck", "motors": ["FL_calf_joint"], "level": 0.4}]
    one = evaluate(run, num_envs=4, seconds=1.0, episodes=1)
    two = evaluate(run, num_envs=4, seconds=1.0, episodes=2)
    broken = evaluate(run, num_envs=4, seconds=1.0, episodes=2, malfunctions=stuck)
    assert two["episode_return"] != one["episode_return"]  # the second episode counts
    assert broken["episode_return"] != two["episode_return"]
    assert all(broken[f"{k}_ci95"] >= 0 for k in ("forward_velocity", "survival_rate"))


def test_the_return_by_term_adds_up_to_the_return(finished_run):
    run = load_run(finished_run("ppo"))
    unclipped = {"rewards": {"only_positive": False}}  # clipping would break the sum
    measured = evaluate(run, num_envs=4, seconds=1.0, by_term=True, **unclipped)
    by_term = {k: v for k, v in measured.items() if k.startswith("return_")}
    assert sorted(by_term) == sorted(
        f"return_{name}" for name in run.make_env(1, view="robots").reward_names
    )
    assert sum(by_term.values()) == pytest.approx(measured["episode_return"], rel=1e-9)
    assert measured["return_tracking_lin_vel"] > 0 > measured["return_torques"]
    assert "return_torques" not in evaluate(run, num_envs=4, seconds=1.0)


def test_eval_cli_breaks_a_motor_and_reports_it(finished_run, capsys):
    run = str(finished_run("demos"))
    args = ["eval", run, "--num-envs", "2", "--episodes", "2", "--json"]
    broken = ["--malfunction", "noise", "--branch", "FL_leg", "--level", "0.2"]
    assert main([*args, *broken]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["malfunction"] == {
        "kind": "noise",
        "motors": [],
        "branch": "FL_leg",
        "level": 0.2,
    }
    assert report["episodes"] == 2


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--motor", "FL_calf_joint"], "describe a --malfunction"),
        (["--malfunction", "stuck", "--level", "0.1"], "needs --motor or --branch"),
        (["--malfunction", "stuck", "--motor", "FL_calf_joint"], "needs --level"),
        (
            ["--malfunction", "stuck", "--motor", "FL_elbow", "--level", "0.1"],
            "unknown motor 'FL_elbow'",
        ),
        (
            ["--malfunction", "stuck", "--motor", "FL_calf_joint", "--level", "9"],
            "outside its range",
        ),
    ],
)
def test_eval_cli_bad_malfunctions_are_one_clear_line(finished_run, extra, message, capsys):
    assert main(["eval", str(finished_run("demos")), "--num-envs", "2", *extra]) == 2
    err = capsys.readouterr().err
    assert message in err and len(err.strip().splitlines()) == 1
