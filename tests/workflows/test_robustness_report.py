"""benchmarks/robustness_report.py: a sweep's returns relative to the unbroken policy's, as the
mean over runs ± its 95% confidence half-width."""

from __future__ import annotations

import csv
import importlib.util
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def report():
    spec = importlib.util.spec_from_file_location(
        "robustness_report", ROOT / "benchmarks" / "robustness_report.py"
    )
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def write_sweep(path: Path, rows: list[tuple[str, str, float, float, float, float]]) -> None:
    path.mkdir()
    columns = ["label", "run", "level", "episode_return", "forward_velocity", "survival_rate"]
    with open(path / "robustness.csv", "w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(columns)
        writer.writerows(rows)


def test_the_table_gives_the_mean_and_its_95_percent_half_width_over_runs(report, tmp_path):
    # the unbroken returns: the noise sweep's level 0, return 10 and velocity 0.5 for every run
    runs = [("demos", "demos-s0"), ("demos", "demos-s1"), ("demos", "demos-s2"), ("ppo", "ppo-s0")]
    write_sweep(tmp_path / "ht-noise-FL", [(*run, 0.0, 10.0, 0.5, 1.0) for run in runs])
    # broken: demos returns 5, 6 and 7 of 10 (mean 60%, std 10%), ppo 8 of 10 on its one run
    stuck = tmp_path / "ht-stuck-FL"
    write_sweep(
        stuck,
        [
            ("demos", "demos-s0", 0.3, 5.0, 0.25, 1.0),
            ("demos", "demos-s1", 0.3, 6.0, 0.25, 0.5),
            ("demos", "demos-s2", 0.3, 7.0, 0.25, 0.0),
            ("ppo", "ppo-s0", 0.3, 8.0, 0.4, 1.0),
        ],
    )
    lines = report.markdown(stuck).splitlines()
    assert "mean ± 95% confidence half-width over runs" in lines[0]
    # Student's t with 2 degrees of freedom: 4.303 x 10 / sqrt(3) = 24.8
    assert lines[-2] == "| demos (3) | 60 ± 25 · v 50 · up 50 |"
    assert lines[-1] == "| ppo (1) | 80 · v 80 · up 100 |"  # one run: the mean alone
