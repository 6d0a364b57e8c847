"""Where `mademos compare` trains its runs: one after another in this process (`serial`), or
each as a Ray task on this machine or on a Ray cluster (`ray`, the optional extra
`mademos[ray]`).

Either way a run is trained by `train_run`, which finishes a run directory whatever state it
is in: a finished run is left alone, a stopped (or killed) one resumes from its last
checkpoint exactly, a new one starts from its resolved config. So a task that Ray retries
after its worker died, or a comparison started again, goes on where the run stopped. On a
cluster the run directories must be on a path every node sees.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from mademos.errors import MademosError
from mademos.training import train_config
from mademos.training.run_dir import RunDir
from mademos.training.train_config import TrainConfig
from mademos.training.trainer import Trainer

LAUNCHERS = ("serial", "ray")
RAY_EXTRA = "pip install 'mademos[ray]'"


class Stopped(MademosError):
    """A stop request (Ctrl-C, SIGTERM) ended a run of the comparison early."""


@dataclass(frozen=True)
class PlannedRun:
    """One run of a comparison: its directory and, for a run not yet started, its config
    (resolved and checked before anything is launched)."""

    path: Path
    config: TrainConfig


def is_finished(path: Path) -> bool:
    return RunDir(path).plot_path("learning_curve.png").is_file()


def train_run(planned: PlannedRun) -> bool:
    """Trains one run to its end, resuming it from its last checkpoint where it has one.
    Returns False when a stop request ended it early (with a checkpoint)."""
    files = RunDir(planned.path)
    if is_finished(planned.path):
        return True
    if files.has_checkpoint():
        config = train_config.from_record(files.read_config(), str(files.config_path))
        trainer = Trainer(config, planned.path, resume=True)
    else:
        trainer = Trainer(planned.config, planned.path)
    try:
        trainer.train()
    finally:
        trainer.close()
    return not trainer.stopped


def launch(
    runs: Sequence[PlannedRun],
    launcher: str = "serial",
    address: str | None = None,
    retries: int = 1,
) -> None:
    """Trains every run of `runs` that has not finished, with `launcher` (`serial` or `ray`;
    `address`: the Ray cluster to join, default a local instance; `retries`: how often Ray
    starts a run again, from its checkpoint, after its worker died)."""
    pending = [run for run in runs if not is_finished(run.path)]
    if launcher == "serial":
        for run in pending:
            if not train_run(run):
                raise Stopped(f"stopped during {run.path}; run the same compare again to go on")
    elif launcher == "ray":
        _launch_on_ray(pending, address, retries)
    else:
        raise MademosError(f"unknown launcher '{launcher}'; choose one of {', '.join(LAUNCHERS)}")


def cpus(config: TrainConfig) -> int:
    """The cores a run keeps busy: its physics threads or its torch threads, the more."""
    return max(config.env.sim.nthread, config.runner.torch_threads, 1)


def gpus(config: TrainConfig) -> int:
    """1 for a run that asks for `cuda`; an `auto` run takes a GPU only where its node has one
    free, so it reserves none."""
    return 1 if config.runner.device == "cuda" else 0


def _launch_on_ray(runs: Sequence[PlannedRun], address: str | None, retries: int) -> None:
    try:
        import ray
    except ImportError:
        raise MademosError(f"--launcher ray needs Ray, an optional extra: {RAY_EXTRA}") from None
    if not runs:
        return
    start_ray(address)
    # Ray gives each worker OMP_NUM_THREADS = its num_cpus, which torch takes as its threads
    task = ray.remote(train_run)
    started = {
        task.options(
            num_cpus=cpus(run.config), num_gpus=gpus(run.config), max_retries=retries
        ).remote(run): run
        for run in runs
    }
    try:
        finished = _results(ray, started)
    except KeyboardInterrupt:
        # each task's trainer takes the cancel as its Ctrl-C: it stops at the next iteration
        # boundary with a checkpoint
        for ref in started:
            ray.cancel(ref)
        ray.wait(list(started), num_returns=len(started), timeout=120)
        raise Stopped("stopped; run the same compare again to go on") from None
    stopped = [run.path for run, ended in finished if not ended]
    if stopped:
        raise Stopped(f"stopped during {', '.join(map(str, stopped))}; run the same compare again")


def start_ray(address: str | None = None, num_cpus: int | None = None) -> None:
    """Joins the Ray cluster at `address`, or starts a local instance (of `num_cpus` cores,
    default all), unless this process is connected already."""
    import ray

    if ray.is_initialized():
        return
    if address is None:
        # Ray runs its workers at nice 15, and on a machine with other work they starve; here
        # the trainings are the work
        os.environ.setdefault("RAY_worker_niceness", "0")
    ray.init(address=address, num_cpus=num_cpus, include_dashboard=False, log_to_driver=False)


def _results(ray, started: dict) -> list[tuple[PlannedRun, bool]]:
    """Waits for every task; a run that failed fails the comparison with its own message."""
    results = []
    for ref, run in started.items():
        try:
            results.append((run, ray.get(ref)))
        except ray.exceptions.RayTaskError as err:
            cause = err.cause if isinstance(err.cause, MademosError) else err
            raise MademosError(f"{run.path}: {cause}") from None
        except (ray.exceptions.WorkerCrashedError, ray.exceptions.NodeDiedError) as err:
            raise MademosError(
                f"{run.path}: its Ray worker died ({type(err).__name__}); run the same compare "
                "again to resume it from its last checkpoint"
            ) from None
    return results
