"""RunDir: the layout of a run directory, checkpoints kept and named, clear errors."""

from __future__ import annotations

import pytest

from mademos import MademosError
from mademos.training.checkpoint import load
from mademos.training.run_dir import RunDir


def test_a_new_run_directory_is_created_with_its_parents(tmp_path):
    run = RunDir(tmp_path / "a" / "b")
    assert run.is_empty()
    run.create()
    assert run.path.is_dir() and run.is_empty()
    run.write_config({"algo": "demos", "env_name": "quadruped_flat"})
    assert not run.is_empty()
    assert run.read_config() == {"algo": "demos", "env_name": "quadruped_flat"}
    assert run.config_path == tmp_path / "a" / "b" / "config.yaml"


def test_a_file_in_the_way_is_a_clear_error(tmp_path):
    (tmp_path / "run").write_text("x")
    with pytest.raises(MademosError, match="is a file"):
        RunDir(tmp_path / "run").create()


def test_require_names_the_action_and_the_missing_config(tmp_path):
    with pytest.raises(MademosError, match=r"^eval .*: not a mademos run directory \(no config"):
        RunDir(tmp_path).require("eval")


def test_checkpoints_keep_the_newest_and_last_is_the_newest(tmp_path):
    run = RunDir(tmp_path)
    for iteration in (0, 50, 100, 150):
        run.save_checkpoint({"iteration": iteration}, iteration, keep=2)
    kept = sorted(p.name for p in run.checkpoints.iterdir())
    assert kept == ["iter_000100.pt", "iter_000150.pt", "last.pt"]  # no temporary files left
    assert run.has_checkpoint()
    assert load(run.checkpoint("last"))["iteration"] == 150
    assert load(run.checkpoint("100"))["iteration"] == 100
    assert load(run.checkpoint("iter_000100.pt"))["iteration"] == 100
    assert run.checkpoint("7").name == "iter_000007.pt"  # missing: the caller reports it


def test_forgetting_an_unsaved_start_removes_config_and_metrics_only(tmp_path):
    run = RunDir(tmp_path)
    run.write_config({"algo": "ppo"})
    run.metrics_path.write_text("iteration\n")
    (tmp_path / "notes.txt").write_text("mine")
    run.forget_unsaved_start()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["notes.txt"]


def test_plots_go_into_their_folder(tmp_path):
    path = RunDir(tmp_path).plot("learning_curve.png")
    assert path == tmp_path / "plots" / "learning_curve.png" and path.parent.is_dir()
