"""`mademos export`: the exported modules give the loaded run's actions, are named for their
checkpoint, say what they hold, and are written without warnings."""

from __future__ import annotations

import json
import shutil
import warnings

import numpy as np
import pytest
import torch

from mademos.cli import main
from mademos.loaded_run import load_run
from mademos.workflows.decouple import decouple_run
from mademos.workflows.policy_export import METADATA, export_run


def load_pt2(path):
    extra = {METADATA: ""}
    program = torch.export.load(str(path), extra_files=extra)
    return program.module(), json.loads(extra[METADATA])


@pytest.mark.parametrize("algo", ["demos", "ppo", "mappo"])
def test_exported_programs_act_as_the_run_does(algo, finished_run, tmp_path, capsys):
    run_dir = shutil.copytree(finished_run(algo), tmp_path / "run")
    checkpoint = "last"
    if algo == "demos":  # with a mask that matters
        decouple_run(run_dir, eta=1e9, num_envs=2, steps=5)
        checkpoint = "decoupled"
    assert main(["export", str(run_dir), "--checkpoint", checkpoint]) == 0
    written = capsys.readouterr().out.split()
    run = load_run(run_dir, checkpoint)
    env = run.make_env(3)  # another batch size than the exported example's
    obs, _ = env.reset(seed=0)
    merged = env.merge(obs)
    policy, metadata = load_pt2(run_dir / "export" / f"policy-{checkpoint}.pt2")
    actions = policy(torch.as_tensor(merged)).detach().numpy()
    np.testing.assert_allclose(actions, run.policy(merged), rtol=1e-5, atol=1e-6)
    assert metadata["checkpoint"] == checkpoint and metadata["algo"] == algo
    assert metadata["iteration"] == run.checkpoint["iteration"]
    if algo == "ppo":
        assert written == [str(run_dir / "export" / "policy-last.pt2")]
    else:
        agent_policy = run.agent_policy()
        for agent in env.agents:
            branch, about = load_pt2(run_dir / "export" / f"{agent}-{checkpoint}.pt2")
            got = branch(torch.as_tensor(obs[agent])).detach().numpy()
            expected = np.stack([agent_policy(agent, o) for o in obs[agent]])
            np.testing.assert_allclose(got, expected, rtol=1e-5, atol=1e-6)
            assert about["module"] == agent
    env.close()


def test_exports_of_two_checkpoints_sit_side_by_side_in_out(finished_run, tmp_path, capsys):
    run_dir = shutil.copytree(finished_run("ppo"), tmp_path / "run")
    out = tmp_path / "deploy"
    assert main(["export", str(run_dir), "--checkpoint", "0", "--out", str(out)]) == 0
    assert main(["export", str(run_dir), "--out", str(out)]) == 0
    assert sorted(p.name for p in out.iterdir()) == ["policy-iter0.pt2", "policy-last.pt2"]
    first, _ = load_pt2(out / "policy-iter0.pt2")
    last, _ = load_pt2(out / "policy-last.pt2")
    obs = torch.randn(4, load_run(run_dir).actor_critic.obs_normalizer.mean.shape[0])
    assert not torch.allclose(first(obs), last(obs))  # two policies, neither overwritten


@pytest.mark.parametrize("format", ["pt2", "onnx"])
def test_exporting_warns_nothing(format, finished_run, tmp_path):
    if format == "onnx":
        pytest.importorskip("onnxscript")
    run_dir = shutil.copytree(finished_run("demos"), tmp_path / "run")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        export_run(run_dir, format=format)


def test_torchscript_still_loads_for_libtorch(finished_run, tmp_path):
    run_dir = shutil.copytree(finished_run("ppo"), tmp_path / "run")
    (path,) = export_run(run_dir, format="torchscript")
    extra = {METADATA: ""}
    policy = torch.jit.load(str(path), _extra_files=extra)
    run = load_run(run_dir)
    obs = np.random.default_rng(0).normal(size=(3, run.actor_critic.obs_normalizer.mean.shape[0]))
    got = policy(torch.as_tensor(obs, dtype=torch.float32)).detach().numpy()
    np.testing.assert_allclose(got, run.policy(obs), rtol=1e-5, atol=1e-5)
    assert json.loads(extra[METADATA])["checkpoint"] == "last"


@pytest.mark.parametrize("algo", ["demos", "ppo"])
def test_onnx_modules_act_as_the_run_does(algo, finished_run, tmp_path, capsys):
    runtime = pytest.importorskip("onnxruntime")
    pytest.importorskip("onnxscript")
    run_dir = shutil.copytree(finished_run(algo), tmp_path / "run")
    assert main(["export", str(run_dir), "--format", "onnx"]) == 0
    written = capsys.readouterr().out.split()
    assert all(path.endswith("-last.onnx") for path in written)
    run = load_run(run_dir)
    env = run.make_env(5)  # another batch size than the exported example's
    obs, _ = env.reset(seed=0)
    merged = env.merge(obs).astype(np.float32)
    policy = runtime.InferenceSession(str(run_dir / "export" / "policy-last.onnx"))
    actions = policy.run(["action"], {"obs": merged})[0]
    np.testing.assert_allclose(actions, run.policy(merged), rtol=1e-4, atol=1e-5)
    metadata = policy.get_modelmeta().custom_metadata_map[METADATA]
    assert json.loads(metadata)["env"] == "quadruped_flat"
    if algo == "demos":
        branch = runtime.InferenceSession(str(run_dir / "export" / "FL_leg-last.onnx"))
        got = branch.run(["action"], {"obs": obs["FL_leg"].astype(np.float32)})[0]
        expected = np.stack([run.agent_policy()("FL_leg", o) for o in obs["FL_leg"]])
        np.testing.assert_allclose(got, expected, rtol=1e-4, atol=1e-5)
    env.close()
