"""Making a shipped policy (`mademos.pretrained`) from a finished run: its config and its
policy's networks and normalizers, in float16 where the actions stay within the tolerance,
with how it was made.

    python -c "from mademos.workflows.shipping import ship; ship('RUN', 'humanoid_terrain',
        command='mademos train ...', cost='...')"
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import torch

from mademos.config import to_dict
from mademos.loaded_run import LoadedRun, load_run
from mademos.pretrained import ACTION_TOLERANCE, FOLDER, MADE
from mademos.training import checkpoint as checkpoints
from mademos.training.run_dir import RunDir

PROBE_ROBOTS, PROBE_STEPS = 64, 200


def ship(
    source: str | Path,
    name: str,
    checkpoint: str = "last",
    into: str | Path = FOLDER,
    **made: Any,
) -> dict[str, Any]:
    """Writes `into/name/` from the run `source`'s `checkpoint`; `made` (the training command,
    its cost, ...) goes into made.json with the commit that trained it, the steps, the storage
    type and the largest action difference float16 storage causes (stored in float32 above the
    tolerance). Returns made.json's content."""
    run = load_run(source, checkpoint)
    observations = visited_observations(run)
    exact = run.policy(observations)
    # copies: load_state_dict below writes into the very tensors state_dict() returns
    state = {k: v.clone() for k, v in run.actor_critic.state_dict().items()}
    # float64 entries (the normalizers' counts, which overflow float16) stay as they are
    half = {k: v.half() if v.dtype == torch.float32 else v for k, v in state.items()}
    run.actor_critic.load_state_dict(half)  # float32 parameters, float16 values
    difference = float(np.abs(run.policy(observations) - exact).max())
    kept = half if difference <= ACTION_TOLERANCE else state
    files = RunDir(Path(into) / name)
    files.path.mkdir(parents=True, exist_ok=True)
    (files.path / "checkpoints").mkdir(exist_ok=True)
    files.write_config(to_dict(run.config))
    payload = {
        **run.checkpoint,
        "config": to_dict(run.config),
        "policy": kept,
        "decoupling": run.decoupling,
    }
    checkpoints.save_atomic(payload, files.checkpoint("last"))
    record = {
        # the commit that trained it, from the run's record (a path would name one machine)
        "commit": run.config.record.git_commit,
        "checkpoint": checkpoint,
        **run.checkpoint,
        "storage": "float16" if kept is half else "float32",
        "float16_max_action_difference": difference,
        **made,
    }
    (files.path / MADE).write_text(json.dumps(record, indent=2) + "\n")
    return record


def visited_observations(run: LoadedRun) -> np.ndarray:
    """[PROBE_ROBOTS * PROBE_STEPS, D] global observations the run's policy meets in its own
    env (seed 0)."""
    env = run.make_env(PROBE_ROBOTS, view="robots")
    seen = []
    try:
        obs, _ = env.reset(seed=0)
        with torch.no_grad():
            for _ in range(PROBE_STEPS):
                seen.append(obs)
                obs, *_ = env.step(run.policy(obs))
    finally:
        env.close()
    return np.concatenate(seen)
