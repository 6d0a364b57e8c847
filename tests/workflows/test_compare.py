"""`mademos compare`: missing runs trained, finished ones reused, curves and a table."""

from __future__ import annotations

import json

import pytest

from mademos.cli import main


def test_compare_trains_what_is_missing_and_reuses_what_is_there(tmp_path, capsys):
    out = tmp_path / "runs"
    args = ["compare", "--env", "quadruped_flat", "--algos", "demos,ppo", "--seeds", "0,1"]
    options = ["--steps", "96", "--num-envs", "4", "--eval-envs", "2", "--out", str(out)]
    settings = ["--set", "runner.progress=false", "--set", "runner.precision=float32"]
    assert main([*args, *options, *settings]) == 0
    names = sorted(p.name for p in out.iterdir() if p.is_dir())
    assert names == [f"quadruped_flat-{a}-s{s}" for a in ("demos", "ppo") for s in (0, 1)]
    markdown = (out / "quadruped_flat-comparison.md").read_text()
    assert "| demos | 0,1 | 96 |" in markdown and "| ppo | 0,1 |" in markdown  # not "0.0M"
    assert "| reward term | demos | ppo |" in markdown and "| gait_pose |" in markdown
    assert len(json.loads((out / "quadruped_flat-comparison.json").read_text())) == 4
    assert (out / "quadruped_flat-learning_curves.png").stat().st_size > 0
    seed_of = json.loads((out / "quadruped_flat-comparison.json").read_text())[1]["seed"]
    assert seed_of == 1
    checkpoint = out / "quadruped_flat-demos-s0" / "checkpoints" / "last.pt"
    before = checkpoint.stat().st_mtime_ns
    capsys.readouterr()
    assert main([*args, *options, *settings]) == 0  # all finished: nothing trains again
    assert checkpoint.stat().st_mtime_ns == before
    assert "| demos |" in capsys.readouterr().out
    other = ["compare", "--env", "humanoid_flat", "--algos", "ppo", "--seeds", "0"]
    assert main([*other, *options, *settings]) == 0  # another env's comparison beside it
    assert (out / "quadruped_flat-comparison.md").read_text() == markdown
    assert "| ppo | 0 |" in (out / "humanoid_flat-comparison.md").read_text()


def test_an_unknown_algorithm_is_refused(tmp_path, capsys):
    args = ["compare", "--env", "quadruped_flat", "--algos", "demos,sac", "--out", str(tmp_path)]
    with pytest.raises(SystemExit) as stop:
        main(args)
    assert stop.value.code == 2
    assert "unknown sac; choose from demos, ppo, mappo" in capsys.readouterr().err


def test_the_table_gives_each_mean_with_its_95_percent_interval_over_seeds():
    from mademos.workflows.compare import seeds_ci95, table

    returns = [38.0, 39.0, 40.0]  # sample std 1: t(0.975, 2) 4.303 / sqrt(3) = 2.484
    rows = [
        {"label": "demos", "seed": s, "env_steps": 10, "forward_velocity": 0.5,
         "survival_rate": 1.0, "episode_return": r}
        for s, r in enumerate(returns)
    ]  # fmt: skip
    assert seeds_ci95(returns) == pytest.approx(2.484, abs=1e-3)
    assert "| demos | 0,1,2 | 10 | 0.500 ± 0.000 | 1.000 ± 0.000 | 39.000 ± 2.484 |" in table(rows)
    assert "| 38.000 |" in table(rows[:1])  # one seed: no interval
