"""The run's plots: drawn for any length of run without a warning."""

from __future__ import annotations

import warnings

import pytest

from mademos.training.plots import connection_column, connection_grid

BRANCHES = ["left_arm", "right_arm", "left_leg", "right_leg"]


@pytest.mark.parametrize("iterations", [1, 2, 50])
def test_the_connection_grid_draws_any_run_without_warnings(tmp_path, iterations):
    steps = [6144.0 * (k + 1) for k in range(iterations)]
    metrics = {"env_steps": steps}
    for source in BRANCHES:
        for target in BRANCHES:
            if source != target:
                metrics[connection_column(source, target)] = [0.1] * iterations
    path = tmp_path / "grid.png"
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        connection_grid(metrics, BRANCHES, path, threshold=0.04)
    assert path.stat().st_size > 10_000
