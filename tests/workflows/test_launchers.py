"""`mademos compare --launcher ray`: the same runs as the serial launcher, a killed worker's run
resumed exactly by the next comparison, and clear errors."""

from __future__ import annotations

import os
import signal
import sys
import threading
import time

import pytest

from mademos.errors import MademosError
from mademos.training.run_dir import RunDir
from mademos.workflows import launchers
from mademos.workflows.compare import compare, planned_runs
from tests.training.runs import EASY, TIMING, rows

# one core per run: two tasks at once on the 2-CPU Ray instance
SETTINGS = {"runner.precision": "float32", "runner.torch_threads": 1, "env.sim.nthread": 1, **EASY}
TINY = {"runner.num_envs": 4, "runner.total_steps": 96, "runner.progress": False}


def without_timing(run_dir):
    return [{k: v for k, v in row.items() if k not in TIMING} for row in rows(run_dir)]


@pytest.fixture(scope="module")
def ray():
    ray = pytest.importorskip("ray", reason="the optional extra mademos[ray]")
    launchers.start_ray(num_cpus=2)
    yield ray
    ray.shutdown()


def test_ray_trains_the_runs_the_serial_launcher_trains(ray, tmp_path):
    tables = {}
    for launcher in ("serial", "ray"):
        out = tmp_path / launcher
        tables[launcher] = compare(
            "quadruped_flat", ["demos", "ppo"], [0, 1], out, TINY, SETTINGS, 2, launcher=launcher
        )
    assert tables["ray"] == tables["serial"]
    for name in ("demos-s0", "demos-s1", "ppo-s0", "ppo-s1"):
        run = f"quadruped_flat-{name}"
        assert without_timing(tmp_path / "ray" / run) == without_timing(tmp_path / "serial" / run)


def test_a_killed_workers_run_resumes_exactly_when_the_comparison_runs_again(ray, tmp_path):
    longer = {**TINY, "runner.total_steps": 4 * 24 * 40, "runner.save_interval": 2}
    (killed,) = planned_runs("quadruped_flat", ["demos"], [0], tmp_path / "ray", longer, SETTINGS)
    (reference,) = planned_runs(
        "quadruped_flat", ["demos"], [0], tmp_path / "serial", longer, SETTINGS
    )
    launchers.launch([reference])
    checkpoint = RunDir(killed.path).checkpoints / "iter_000004.pt"
    killer = threading.Thread(target=kill_the_worker_after, args=(checkpoint,), daemon=True)
    killer.start()
    with pytest.raises(MademosError, match=r"worker died.*run the same compare again"):
        launchers.launch([killed], "ray", retries=0)
    killer.join()
    assert not launchers.is_finished(killed.path)
    launchers.launch([killed], "ray", retries=0)  # the same comparison again: it resumes
    assert without_timing(killed.path) == without_timing(reference.path)


def kill_the_worker_after(checkpoint, timeout=300):
    """SIGKILLs the Ray worker that trains (its process title is `ray::train_run`) once the
    run has written `checkpoint`."""
    import psutil

    deadline = time.monotonic() + timeout
    while not checkpoint.is_file() and time.monotonic() < deadline:
        time.sleep(0.05)
    for process in psutil.process_iter(["cmdline"]):
        if "ray::train_run" in " ".join(process.info["cmdline"] or []):
            os.kill(process.pid, signal.SIGKILL)


def test_a_bad_setting_fails_before_anything_is_launched(tmp_path):
    with pytest.raises(MademosError, match=r"ppo\.learning_rate"):
        compare(
            "quadruped_flat",
            ["ppo"],
            [0],
            tmp_path,
            TINY,
            {"ppo.learning_rate": "fast"},
            launcher="ray",
        )
    assert not any(tmp_path.glob("quadruped_flat-ppo-s0"))


def test_ray_without_the_extra_is_one_clear_error(tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "ray", None)  # `import ray` fails as if not installed
    runs = planned_runs("quadruped_flat", ["ppo"], [0], tmp_path, TINY, SETTINGS)
    with pytest.raises(MademosError, match=r"needs Ray.*pip install 'mademos\[ray\]'"):
        launchers.launch(runs, "ray")


def test_address_without_ray_is_refused(tmp_path, capsys):
    from mademos.cli import main

    args = ["compare", "--env", "quadruped_flat", "--out", str(tmp_path), "--address", "auto"]
    assert main(args) == 2
    assert "--address is the Ray cluster's: it needs --launcher ray" in capsys.readouterr().err
