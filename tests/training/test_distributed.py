"""Data-parallel training: two CPU trainer processes under torchrun (gloo) stay identical, only
rank 0 writes, the metrics count both ranks' robots, and resume continues exactly."""

from __future__ import annotations

import subprocess
import sys
import textwrap

import pytest
import torch

from tests.training.runs import rows

ROBOTS, STEPS = 8, 24  # per rank, per iteration

TRAIN = (
    textwrap.dedent(
        """
    import os, sys
    from pathlib import Path
    import torch
    from mademos.training import train_config
    from mademos.training.loggers import CsvLogger
    from mademos.training.run_dir import RunDir
    from mademos.training.trainer import Trainer

    out, iterations, resume = Path(sys.argv[1]), int(sys.argv[2]), sys.argv[3] == "resume"
    rank = int(os.environ["RANK"])
    if rank != 0:  # a write by any other rank fails the run
        def refuse(*args, **kwargs):
            raise AssertionError(f"rank {rank} wrote into the run")
        for owner, name in ((RunDir, "create"), (RunDir, "write_config"),
                            (RunDir, "save_checkpoint"), (CsvLogger, "log"),
                            (CsvLogger, "truncate_after")):
            setattr(owner, name, refuse)
    steps = ROBOTS * STEPS * 2 * iterations
    if resume:
        record = RunDir(out / "run").read_config()
        config = train_config.from_record(record, "config.yaml")
        config.runner.total_steps = steps
    else:
        config = train_config.resolve(
            "demos", "quadruped_flat",
            flags={"runner.num_envs": ROBOTS, "runner.total_steps": steps,
                   "runner.progress": False, "runner.save_interval": 1},
            assignments={"runner.precision": "float32", "env.episode_length_s": 0.5},
        )
    trainer = Trainer(config, out / "run", resume=resume)
    trainer.train()
    torch.save(
        {"policy": trainer.actor_critic.state_dict(), "lr": trainer.ppo.learning_rate},
        out / f"rank{rank}.pt",
    )
    trainer.close()
    trainer.group.close()
    """
    )
    .replace("ROBOTS", str(ROBOTS))
    .replace("STEPS", str(STEPS))
)


def torchrun(script, out, iterations, mode="new"):
    done = subprocess.run(
        [
            sys.executable,
            "-m",
            "torch.distributed.run",
            "--standalone",
            "--nproc_per_node=2",
            str(script),
            str(out),
            str(iterations),
            mode,
        ],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert done.returncode == 0, done.stderr[-3000:]


@pytest.fixture
def script(tmp_path):
    path = tmp_path / "train.py"
    path.write_text(TRAIN)
    return path


def states(out):
    return [torch.load(out / f"rank{r}.pt", weights_only=True) for r in (0, 1)]


def test_two_processes_stay_identical_and_resume_exactly(script, tmp_path):
    straight, resumed = tmp_path / "straight", tmp_path / "resumed"
    torchrun(script, straight, 4)
    torchrun(script, resumed, 2)
    torchrun(script, resumed, 4, "resume")

    zero, one = states(straight)
    assert zero["lr"] == one["lr"]
    for name, tensor in zero["policy"].items():  # networks, normalizers, DEMOS mask
        assert torch.equal(tensor, one["policy"][name]), name
    metrics = rows(straight / "run")
    assert [float(r["env_steps"]) for r in metrics] == [
        2 * ROBOTS * STEPS * i for i in (1, 2, 3, 4)
    ]

    again = states(resumed)[0]
    for name, tensor in zero["policy"].items():
        assert torch.equal(tensor, again["policy"][name]), name
    assert rows(resumed / "run") == metrics_without_timing(metrics, rows(resumed / "run"))


def metrics_without_timing(reference, other):
    """`other` with the timing columns of `reference` (wall-clock times never repeat)."""
    timing = {"steps_per_s", "collect_s", "update_s"}
    assert [{k: v for k, v in r.items() if k not in timing} for r in reference] == [
        {k: v for k, v in r.items() if k not in timing} for r in other
    ]
    return other


def test_a_run_of_two_processes_does_not_resume_in_one(script, tmp_path, capsys):
    from mademos.cli import main

    torchrun(script, tmp_path, 1)
    assert main(["train", "--resume", str(tmp_path / "run")]) == 2
    assert "trained with 2 processes; resume it with 2" in capsys.readouterr().err
