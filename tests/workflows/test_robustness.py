"""`mademos robustness`: a malfunction's level swept over runs of one env."""

from __future__ import annotations

import csv
import shutil

import pytest

from mademos.cli import main
from mademos.workflows.decouple import decouple_run


def test_a_sweep_writes_its_csv_and_plot_with_demos_removal_as_its_own_line(
    finished_run, tmp_path, capsys
):
    demos = shutil.copytree(finished_run("demos"), tmp_path / "demos")
    decouple_run(demos, eta=1e9, num_envs=2, steps=5)
    runs = [str(demos), str(finished_run("ppo"))]
    args = ["robustness", *runs, "--malfunction", "stuck", "--motor", "FL_calf_joint"]
    out = tmp_path / "out"
    options = ["--levels", "-0.3,0", "--num-envs", "2", "--out", str(out)]
    assert main([*args, *options]) == 0
    with open(out / "robustness.csv", newline="") as handle:
        rows = list(csv.DictReader(handle))
    assert [(r["label"], float(r["level"])) for r in rows] == [
        ("demos", -0.3),
        ("demos", 0.0),
        ("demos(removal)", -0.3),
        ("demos(removal)", 0.0),
        ("ppo", -0.3),
        ("ppo", 0.0),
    ]
    assert all(float(r["survival_rate"]) >= 0 for r in rows)
    assert (out / "robustness.png").stat().st_size > 0
    assert "written:" in capsys.readouterr().out


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--motor", "FL_elbow", "--levels", "0.1"], "unknown motor 'FL_elbow'"),
        (["--branch", "tail", "--levels", "0.1"], "unknown branch 'tail'"),
        (["--motor", "FL_calf_joint", "--levels", "9"], "outside its range"),
        (["--levels", "0.1"], "needs --motor or --branch"),
    ],
)
def test_bad_sweeps_are_one_clear_line(finished_run, tmp_path, extra, message, capsys):
    args = ["robustness", str(finished_run("ppo")), "--malfunction", "stuck", *extra]
    assert main([*args, "--num-envs", "2", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert message in err and len(err.strip().splitlines()) == 1


def test_runs_of_different_envs_are_refused(finished_run, tmp_path, capsys):
    other = shutil.copytree(finished_run("ppo"), tmp_path / "other")
    config = (other / "config.yaml").read_text()
    (other / "config.yaml").write_text(config.replace("env_name: quadruped_flat", "env_name: x"))
    args = ["robustness", str(finished_run("ppo")), str(other), "--malfunction", "noise"]
    options = ["--motor", "FL_calf_joint", "--levels", "0.1", "--out", str(tmp_path / "o")]
    assert main([*args, *options]) == 2
    assert "compares runs of one env" in capsys.readouterr().err


def test_a_sweep_into_its_own_out_evaluates_only_what_it_lacks(finished_run, tmp_path, monkeypatch):
    from mademos.workflows import robustness

    calls = []
    real = robustness.evaluate

    def counted(run, num_envs, **options):
        calls.append(options["malfunctions"][0]["level"])
        return real(run, num_envs, **options)

    monkeypatch.setattr(robustness, "evaluate", counted)
    broken = {"kind": "noise", "motors": ["FL_calf_joint"], "branch": None}
    run, out = [finished_run("ppo")], tmp_path / "out"
    first = robustness.sweep(run, broken, [0.0, 0.5], out, num_envs=2)
    again = robustness.sweep(run, broken, [0.0, 0.5, 1.0], out, num_envs=2)
    assert calls == [0.0, 0.5, 1.0]
    assert again[:2] == first
    with open(out / "robustness.csv", newline="") as handle:
        assert [float(r["level"]) for r in csv.DictReader(handle)] == [0.0, 0.5, 1.0]


def test_a_sweep_of_another_malfunction_into_the_same_out_is_refused(finished_run, tmp_path):
    from mademos.errors import MademosError
    from mademos.workflows.robustness import sweep

    noise = {"kind": "noise", "motors": ["FL_calf_joint"], "branch": None}
    sweep([finished_run("ppo")], noise, [0.5], tmp_path, num_envs=2)
    with pytest.raises(MademosError, match=r"holds another sweep \(noise on FL_calf_joint"):
        sweep([finished_run("ppo")], {**noise, "kind": "stuck"}, [0.5], tmp_path, num_envs=2)
