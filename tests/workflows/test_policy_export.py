"""`mademos export`: the TorchScript modules give the loaded run's actions."""

from __future__ import annotations

import shutil

import numpy as np
import pytest
import torch

from mademos.cli import main
from mademos.loaded_run import load_run
from mademos.workflows.decouple import decouple_run


@pytest.mark.parametrize("algo", ["demos", "ppo", "mappo"])
def test_exported_modules_act_as_the_run_does(algo, finished_run, tmp_path, capsys):
    run_dir = shutil.copytree(finished_run(algo), tmp_path / "run")
    checkpoint = "last"
    if algo == "demos":  # with a mask that matters
        decouple_run(run_dir, eta=1e9, num_envs=2, steps=5)
        checkpoint = "decoupled"
    assert main(["export", str(run_dir), "--checkpoint", checkpoint]) == 0
    written = capsys.readouterr().out.split()
    run = load_run(run_dir, checkpoint)
    env = run.make_env(3)
    obs, _ = env.reset(seed=0)
    merged = env.merge(obs)
    policy = torch.jit.load(str(run_dir / "export" / "policy.pt"))
    actions = policy(torch.as_tensor(merged)).detach().numpy()
    np.testing.assert_allclose(actions, run.policy(merged), rtol=1e-5, atol=1e-6)
    if algo == "ppo":
        assert written == [str(run_dir / "export" / "policy.pt")]
    else:
        agent_policy = run.agent_policy()
        for agent in env.agents:
            branch = torch.jit.load(str(run_dir / "export" / f"{agent}.pt"))
            got = branch(torch.as_tensor(obs[agent])).detach().numpy()
            expected = np.stack([agent_policy(agent, o) for o in obs[agent]])
            np.testing.assert_allclose(got, expected, rtol=1e-5, atol=1e-6)
    env.close()


@pytest.mark.parametrize("algo", ["demos", "ppo"])
def test_onnx_modules_act_as_the_run_does(algo, finished_run, tmp_path, capsys):
    runtime = pytest.importorskip("onnxruntime")
    pytest.importorskip("onnxscript")
    run_dir = shutil.copytree(finished_run(algo), tmp_path / "run")
    assert main(["export", str(run_dir), "--format", "onnx"]) == 0
    written = capsys.readouterr().out.split()
    assert all(path.endswith(".onnx") for path in written)
    run = load_run(run_dir)
    env = run.make_env(5)  # another batch size than the exported example's
    obs, _ = env.reset(seed=0)
    merged = env.merge(obs).astype(np.float32)
    policy = runtime.InferenceSession(str(run_dir / "export" / "policy.onnx"))
    actions = policy.run(["action"], {"obs": merged})[0]
    np.testing.assert_allclose(actions, run.policy(merged), rtol=1e-4, atol=1e-5)
    if algo == "demos":
        branch = runtime.InferenceSession(str(run_dir / "export" / "FL_leg.onnx"))
        got = branch.run(["action"], {"obs": obs["FL_leg"].astype(np.float32)})[0]
        expected = np.stack([run.agent_policy()("FL_leg", o) for o in obs["FL_leg"]])
        np.testing.assert_allclose(got, expected, rtol=1e-4, atol=1e-5)
    env.close()
