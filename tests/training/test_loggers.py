"""Loggers besides metrics.csv: TensorBoard event files that hold the metrics, several loggers at
once, wandb's project setting, and a failing logger that never stops training."""

from __future__ import annotations

import pytest

from mademos.errors import ConfigError
from mademos.training.trainer import Trainer
from tests.training.runs import config, rows


def scalars(folder, tag):
    accumulator = pytest.importorskip(
        "tensorboard.backend.event_processing.event_accumulator"
    ).EventAccumulator(str(folder))
    accumulator.Reload()
    return [(event.step, event.value) for event in accumulator.Scalars(tag)]


def test_tensorboard_and_wandb_together_log_what_metrics_csv_holds(tmp_path, monkeypatch):
    pytest.importorskip("tensorboard")
    wandb = pytest.importorskip("wandb")
    monkeypatch.setenv("WANDB_MODE", "offline")
    started = {}
    init = wandb.init

    def recording(**kwargs):
        started.update(kwargs)
        return init(**kwargs)

    monkeypatch.setattr(wandb, "init", recording)
    settings = {"runner.logger": "wandb,tensorboard", "runner.project": "carry-a-box"}
    trainer = Trainer(config("ppo", iterations=2, **settings), tmp_path / "r")
    trainer.train()
    trainer.close()
    metrics = rows(tmp_path / "r")
    logged = scalars(tmp_path / "r" / "tensorboard", "reward")
    assert [step for step, _ in logged] == [int(float(r["env_steps"])) for r in metrics]
    csv_values = [float(r["reward"]) for r in metrics]  # 6 significant digits
    assert [value for _, value in logged] == pytest.approx(csv_values, rel=1e-5)
    assert started["project"] == "carry-a-box" and "mode" not in started  # WANDB_MODE rules


@pytest.mark.parametrize(
    ("logger", "module", "opener"),
    [("wandb", "wandb", "init"), ("tensorboard", "torch.utils.tensorboard", "SummaryWriter")],
)
def test_a_failing_logger_never_stops_training(tmp_path, monkeypatch, logger, module, opener):
    backend = pytest.importorskip(module)

    def broken(*args, **kwargs):
        raise OSError("no network, disk full")

    monkeypatch.setattr(backend, opener, broken)
    with pytest.warns(UserWarning, match=f"{logger} logging switched off: no network"):
        trainer = Trainer(config("ppo", iterations=1, **{"runner.logger": logger}), tmp_path / "r")
    trainer.train()
    trainer.close()
    assert len(rows(tmp_path / "r")) == 1


def test_an_unknown_logger_is_refused_before_anything_runs():
    with pytest.raises(ConfigError, match="logger takes some of"):
        config("ppo", **{"runner.logger": "wandb,mlflow"})
