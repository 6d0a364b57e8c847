"""Progress bars on the long workflows: labelled with what runs, drawn only when asked."""

from __future__ import annotations

import re
import shutil

from mademos.cli import main
from mademos.loaded_run import load_run
from mademos.workflows import progress
from mademos.workflows.evaluation import evaluate


def test_labels_nest_and_end_with_their_block():
    assert progress.label() == ""
    with progress.labelled("robustness"), progress.labelled("demos s0 at level 0.3"):
        assert progress.label() == "robustness: demos s0 at level 0.3"
    assert progress.label() == ""


def test_a_library_call_draws_no_bar(finished_run, capsys):
    evaluate(load_run(finished_run("ppo")), num_envs=2, seconds=0.1)
    assert capsys.readouterr().err == ""


def test_eval_shows_a_bar_labelled_with_the_run_and_checkpoint(finished_run, capsys):
    run = finished_run("ppo")
    assert main(["eval", str(run), "--num-envs", "2", "--checkpoint", "0"]) == 0
    err = capsys.readouterr().err
    assert f"eval {run.name} (0)" in err and "step" in err


def test_decouple_shows_what_it_measures_and_cuts(finished_run, tmp_path, capsys):
    run = shutil.copytree(finished_run("demos"), tmp_path / "run")
    args = ["decouple", str(run), "--num-envs", "2", "--steps", "5", "--criterion", "ablation"]
    assert main(args) == 0
    err = capsys.readouterr().err
    assert "measuring the connections" in err and "the policy as it is" in err
    assert re.search(r"cutting \w+->\w+ \(1/\d+\)", err)
