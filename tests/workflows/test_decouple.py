"""`mademos decouple` and decoupled runs: what it writes, how the decoupled policy behaves in
eval, export and further training, and bad input."""

from __future__ import annotations

import json
import shutil

import numpy as np
import pytest
import torch

from mademos.cli import main
from mademos.errors import ConfigError
from mademos.loaded_run import load_run
from mademos.training import train_config
from mademos.training.trainer import Trainer
from mademos.workflows.decouple import decouple_run
from mademos.workflows.evaluation import evaluate
from tests.conftest import FLOAT32

LEGS = ["FL_leg", "FR_leg", "RL_leg", "RR_leg"]
QUICK = {"num_envs": 4, "steps": 20}


@pytest.fixture
def demos_run(finished_run, tmp_path):
    return shutil.copytree(finished_run("demos"), tmp_path / "run")


def test_a_huge_eta_leaves_every_branch_alone_and_writes_the_decoupled_run(demos_run):
    record = decouple_run(demos_run, eta=1e9, **QUICK)
    assert record["subsets"] == [[leg] for leg in LEGS]
    assert len(record["removed"]) == 12 and record["eta"] == 1e9
    assert (demos_run / "checkpoints" / "decoupled.pt").is_file()
    assert json.loads((demos_run / "decoupling.json").read_text())["subsets"] == record["subsets"]
    assert (demos_run / "plots" / "decoupling.png").stat().st_size > 0

    run = load_run(demos_run, checkpoint="decoupled")
    actor = run.actor_critic.actor
    assert torch.equal(actor.mask, actor.branch_motors)
    assert run.subsets == [[leg] for leg in LEGS] and run.decoupling["eta"] == 1e9
    assert repr(run).endswith("decoupled into {FL_leg} {FR_leg} {RL_leg} {RR_leg})")
    assert load_run(demos_run).subsets == [LEGS]  # the last checkpoint is not decoupled

    # every exported branch policy acts on its own motors only
    env = run.make_env(2)
    obs, _ = env.reset(seed=0)
    agent_policy = run.agent_policy()
    for leg, motors in zip(LEGS, actor.branch_motor_lists, strict=True):
        action = agent_policy(leg, obs[leg][0])
        off = np.delete(action, motors)
        assert np.all(off == 0.0) and np.any(action[motors] != 0.0)
    env.close()


def test_the_subsets_policies_add_up_to_the_whole_policy(demos_run):
    decouple_run(demos_run, eta=1e9, **QUICK)
    run = load_run(demos_run, checkpoint="decoupled")
    env = run.make_env(3)
    obs, _ = env.reset(seed=0)
    whole = run.policy(env.merge(obs))
    parts = [run.subset_policy(subset)({a: obs[a] for a in subset}) for subset in run.subsets]
    np.testing.assert_allclose(sum(parts), whole, rtol=1e-5, atol=1e-7)
    one = run.subset_policy(["FL_leg"])({"FL_leg": obs["FL_leg"][0]})
    assert one.shape == (12,) and np.count_nonzero(one) == 3
    with pytest.raises(ValueError, match="takes the observations of"):
        run.subset_policy(["FL_leg"])(obs)
    env.close()


def test_eta_zero_removes_nothing(demos_run):
    record = decouple_run(demos_run, eta=0.0, **QUICK)
    assert record["removed"] == [] and record["subsets"] == [LEGS]
    assert np.all(np.asarray(record["mask"]) == 1.0)


def test_eval_reports_the_decoupled_checkpoint_with_confidence_intervals(demos_run, capsys):
    decouple_run(demos_run, eta=1e9, **QUICK)
    capsys.readouterr()
    args = ["eval", str(demos_run), "--checkpoint", "decoupled", "--num-envs", "4", "--json"]
    assert main(args) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["checkpoint"] == "decoupled"
    for name in ("forward_velocity", "survival_rate", "episode_return"):
        assert report[f"{name}_ci95"] >= 0.0


def test_the_cli_prints_the_subsets(demos_run, capsys):
    assert (
        main(["decouple", str(demos_run), "--eta", "1e9", "--num-envs", "4", "--steps", "5"]) == 0
    )
    out = capsys.readouterr().out
    assert "removed 12 of 12 branch connections" in out
    assert "subset 4: RR_leg" in out


def test_strengths_measured_with_another_p(demos_run):
    """`p=1` measures C with L1 norms: never below the L2 norms of the same outputs."""
    l2 = decouple_run(demos_run, eta=0.0, **QUICK)
    l1 = decouple_run(demos_run, eta=0.0, p=1.0, **QUICK)
    assert l2["p"] == 2.0 and l1["p"] == 1.0
    assert np.all(np.asarray(l1["strength"]) >= np.asarray(l2["strength"]) - 1e-7)
    assert not np.allclose(l1["strength"], l2["strength"])
    assert main(["decouple", str(demos_run), "--p", "0.5", *("--num-envs", "2")]) == 2


def test_keep_nothing_cuts_every_connection_and_cut_cuts_exactly_the_listed(demos_run):
    alone = decouple_run(demos_run, keep="", **QUICK)
    assert alone["rule"] == "keep" and alone["subsets"] == [[leg] for leg in LEGS]
    assert len(alone["removed"]) == 12 and alone["eta"] is None
    fronts = decouple_run(demos_run, keep="FL_leg->FR_leg,FR_leg->FL_leg", **QUICK)
    assert fronts["subsets"] == [["FL_leg", "FR_leg"], ["RL_leg"], ["RR_leg"]]
    one = decouple_run(demos_run, cut="RL_leg->RR_leg", **QUICK)
    assert one["removed"] == [["RL_leg", "RR_leg"]] and one["subsets"] == [LEGS]
    mask = np.asarray(one["mask"])
    assert np.count_nonzero(mask == 0) == 3 and np.all(mask[2, 9:12] == 0)
    assert load_run(demos_run, "decoupled").decoupling["rule"] == "cut"


def test_the_ablation_criterion_cuts_what_costs_less_than_its_bar(demos_run, capsys):
    record = decouple_run(demos_run, criterion="ablation", max_loss=0.0, **QUICK)
    costs = record["connection_costs"]
    assert len(costs) == 12 and record["rule"] == "ablation" and record["max_loss"] == 0.0
    cheap = [[c["from"], c["to"]] for c in costs if c["fraction_lost"] < 0.0]
    assert record["removed"] == cheap  # only cuts that raised the return
    # a connection's cost is exactly what evaluating the policy with it cut shows
    cost = costs[5]
    run = load_run(demos_run)
    whole = evaluate(run, 4, steps=20, per_robot=True)["episode_return"]
    decouple_run(demos_run, cut=f"{cost['from']}->{cost['to']}", **QUICK)
    cut = evaluate(load_run(demos_run, "decoupled"), 4, steps=20)["episode_return"]
    assert whole - cut == pytest.approx(cost["return_lost"], abs=1e-6)
    most = decouple_run(demos_run, criterion="ablation", max_loss=0.5, **QUICK)
    assert most["removed"] == [
        [c["from"], c["to"]] for c in most["connection_costs"] if c["fraction_lost"] < 0.5
    ]
    twice = decouple_run(demos_run, criterion="ablation", episodes=2, **QUICK)
    first = [c["return_lost"] for c in record["connection_costs"]]
    assert twice["episodes"] == 2 and [c["return_lost"] for c in twice["connection_costs"]] != first
    args = ["decouple", str(demos_run), "--criterion", "ablation", "--num-envs", "4"]
    assert main([*args, "--steps", "5"]) == 0
    out = capsys.readouterr().out
    assert "FL_leg->FR_leg: cut alone, the return drops by" in out and "ablation: removed" in out


def _joint_invariants(record: dict, max_loss: float) -> list[dict]:
    """The joint criterion's trials, checked: weakest first, each cut kept exactly when the set
    loses less than `max_loss`, each tried on top of the cuts kept before it."""
    trials, relative = record["connection_costs"], np.asarray(record["relative_strength"])
    index = {name: i for i, name in enumerate(record["branches"])}
    tried = [relative[index[t["from"]], index[t["to"]]] for t in trials]
    assert len(trials) == 12 and tried == sorted(tried) and record["rule"] == "joint"
    assert all(t["cut"] == (t["fraction_lost"] < max_loss) for t in trials)
    assert [t["with_cut"] for t in trials] == [
        sum(earlier["cut"] for earlier in trials[:n]) for n in range(len(trials))
    ]
    assert record["removed"] == [[t["from"], t["to"]] for t in trials if t["cut"]]
    return trials


def test_the_joint_criterion_cuts_weakest_first_while_the_set_costs_less_than_its_bar(
    demos_run, capsys
):
    trials = _joint_invariants(
        decouple_run(demos_run, criterion="joint", max_loss=0.5, **QUICK), 0.5
    )
    assert all(t["cut"] for t in trials)  # a one-iteration policy loses little to any cut
    # a trial's loss is the whole set's: every cut before it and itself, evaluated together
    whole = evaluate(load_run(demos_run), 4, steps=20)["episode_return"]
    decouple_run(demos_run, cut=",".join(f"{t['from']}->{t['to']}" for t in trials), **QUICK)
    cut = evaluate(load_run(demos_run, "decoupled"), 4, steps=20)["episode_return"]
    assert whole - cut == pytest.approx(trials[-1]["return_lost"], abs=1e-6)
    strict = _joint_invariants(
        decouple_run(demos_run, criterion="joint", max_loss=0.0, **QUICK), 0.0
    )
    assert not all(
        t["cut"] for t in strict
    )  # the bar keeps some, and later trials go on without them
    args = ["decouple", str(demos_run), "--criterion", "joint", "--num-envs", "4", "--steps", "5"]
    assert main(args) == 0
    out = capsys.readouterr().out
    assert "cut with 0 more, the return drops by" in out and "joint: removed" in out


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (
            ["--cut", "FL_leg->arm"],
            "--cut: unknown branch 'arm' in 'FL_leg->arm'; branches: FL_leg",
        ),
        (["--keep", "FL_leg->FL_leg"], "--keep: 'FL_leg->FL_leg' is a branch's own outputs"),
        (["--cut", "FL_leg-RL_leg"], "--cut: 'FL_leg-RL_leg' is not a connection FROM->TO"),
        (["--cut", "FL_leg->RL_leg", "--eta", "0.1"], "make the mask by hand; drop --eta"),
        (["--keep", "", "--criterion", "ablation"], "give one of --cut, --keep or --criterion"),
        (["--criterion", "ablation", "--max-loss", "1.5"], "max_loss is a fraction"),
        (["--eta", "-0.1"], "thresholds must be >= 0"),
        (["--eta-motor", "-1"], "thresholds must be >= 0"),
    ],
)
def test_bad_thresholds_are_one_clear_line(demos_run, args, message, capsys):
    assert main(["decouple", str(demos_run), *args, "--num-envs", "2", "--steps", "2"]) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err and len(err.strip().splitlines()) == 1


@pytest.mark.parametrize("algo", ["ppo", "mappo"])
def test_decoupling_a_baseline_is_refused(finished_run, algo, capsys):
    assert main(["decouple", str(finished_run(algo))]) == 2
    assert f"a {algo} run has no connections between branches" in capsys.readouterr().err


def test_decoupling_a_missing_run_is_refused(tmp_path, capsys):
    assert main(["decouple", str(tmp_path / "nothing")]) == 2
    assert "not a mademos run directory" in capsys.readouterr().err


def test_the_motor_level_rule_on_a_shared_motor(tmp_path):
    """FR_hip_joint on both front legs' branches: with a huge eta' each motor keeps only its
    strongest branch, which splits the front legs again."""
    branches = {leg: [f"{leg[:2]}_{j}_joint" for j in ("hip", "thigh", "calf")] for leg in LEGS}
    branches["FL_leg"].append("FR_hip_joint")
    flags = {"runner.num_envs": 8, "runner.total_steps": 8 * 24, "runner.progress": False}
    config = train_config.resolve(
        "demos", "quadruped_flat", flags=flags, assignments={**FLOAT32, "env.branches": branches}
    )
    trainer = Trainer(config, tmp_path / "run")
    trainer.train()
    trainer.close()
    joined = decouple_run(tmp_path / "run", eta=1e9, **QUICK)
    assert joined["removed_motors"] == [] and ["FL_leg", "FR_leg"] in joined["subsets"]
    # the paper's S_j: the shares of the motor's own two branches, which add up to 1
    strength = joined["motor_strength"]["FR_hip_joint"]
    shares = {leg: strength[leg] / (strength["FL_leg"] + strength["FR_leg"]) for leg in strength}
    weaker = min(("FL_leg", "FR_leg"), key=shares.get)
    assert shares["FL_leg"] + shares["FR_leg"] == pytest.approx(1.0)
    split = decouple_run(tmp_path / "run", eta=1e9, eta_motor=0.5, **QUICK)  # between them
    assert split["removed_motors"] == [[weaker, "FR_hip_joint"]]  # the stronger keeps it
    assert split["subsets"] == [[leg] for leg in LEGS]  # no motor driven by two branches
    # an eta' over the stronger owner's share would leave the motor without a policy
    assert (
        main(
            [
                "decouple",
                str(tmp_path / "run"),
                "--eta",
                "1e9",
                "--eta-motor",
                "0.999",
                "--num-envs",
                "4",
                "--steps",
                "20",
            ]
        )
        == 2
    )


def test_decoupling_during_training_keeps_removed_outputs_zero_and_without_gradient(tmp_path):
    flags = {"runner.num_envs": 8, "runner.total_steps": 3 * 8 * 24, "runner.progress": False}
    assignments = {**FLOAT32, "demos.decouple_at": 8 * 24, "demos.threshold": 1e9}
    config = train_config.resolve("demos", "quadruped_flat", flags=flags, assignments=assignments)
    trainer = Trainer(config, tmp_path / "run")
    actor = trainer.actor_critic.actor
    trainer.run_iteration()
    assert torch.equal(actor.mask, actor.branch_motors)  # cut after the first iteration
    trainer.train()  # two more iterations with the mask fixed
    storage = trainer.storage
    obs = storage.obs.reshape(-1, storage.obs.shape[-1])
    outputs = actor.branch_outputs(obs)
    off_branch = actor.branch_motors == 0
    assert torch.all(outputs[:, off_branch] == 0.0)
    outputs.sum().backward()
    last = actor.branches.nets.weights[-1].grad  # [branches, inputs, outputs]
    for i in range(len(LEGS)):
        assert torch.all(last[i][:, off_branch[i]] == 0.0)
    trainer.close()
    resumed = load_run(tmp_path / "run")
    assert torch.equal(resumed.actor_critic.actor.mask, actor.branch_motors)


@pytest.mark.parametrize("algo", ["ppo", "mappo"])
@pytest.mark.parametrize("setting", ["demos.decouple_at=100", "demos.weight=0.5", "demos.p=1"])
def test_demos_settings_are_refused_for_the_baselines(algo, setting, capsys):
    key, value = setting.split("=")
    with pytest.raises(ConfigError, match=f"a {algo} run has no use for them"):
        train_config.resolve(algo, "quadruped_flat", assignments={key: float(value)})
    args = ["train", "--algo", algo, "--env", "quadruped_flat", "--set", setting]
    assert main(args) == 2
    err = capsys.readouterr().err
    assert "DEMOS's settings" in err and len(err.strip().splitlines()) == 1
    assert train_config.resolve(algo, "quadruped_flat").demos is None
    assert train_config.resolve("demos", "quadruped_flat", assignments={key: float(value)})


@pytest.mark.parametrize("last_action", ["own", "none"])
def test_a_run_with_another_last_action_trains_evaluates_and_decouples(last_action, tmp_path):
    flags = {"runner.num_envs": 8, "runner.total_steps": 8 * 24, "runner.progress": False}
    assignments = {**FLOAT32, "env.last_action": last_action}
    config = train_config.resolve("demos", "quadruped_flat", flags=flags, assignments=assignments)
    trainer = Trainer(config, tmp_path / "run")
    trainer.train()
    trainer.close()
    record = decouple_run(tmp_path / "run", **QUICK)
    assert record["subsets"]
    run = load_run(tmp_path / "run", checkpoint="decoupled")
    assert run.config.env.last_action == last_action
    report = evaluate(run, num_envs=2, seconds=0.5)
    assert 0.0 <= report["survival_rate"] <= 1.0
