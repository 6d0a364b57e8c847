"""`mademos train`: train demos, ppo or mappo; writes a run directory."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from mademos.commands import arguments
from mademos.errors import MademosError


def add(commands: argparse._SubParsersAction) -> None:
    train = commands.add_parser(
        "train", formatter_class=arguments.DefaultsShown, help="train demos, ppo or mappo on an env"
    )
    arguments.add_run_arguments(train)
    train.add_argument(
        "--run-dir", help="where to write the run (default: runs/ENV-ALGO-sSEED-TIME)"
    )
    train.add_argument(
        "--video",
        type=float,
        metavar="SECONDS",
        help="at the end, render this many seconds of the final policy into plots/policy.gif",
    )
    train.add_argument(
        "--logger",
        type=lambda text: ",".join(
            arguments.name_list(["none", "csv", "wandb", "tensorboard"])(text)
        ),
        metavar="NAME[,NAME...]",
        help="where metrics go besides metrics.csv: none, or wandb and/or tensorboard "
        "(default: none; wandb is offline without an account)",
    )
    train.add_argument("--resume", metavar="RUN_DIR", help="continue a stopped run")
    train.add_argument(
        "--init-from",
        metavar="RUN_DIR",
        type=arguments.run_path,
        help="start from this run's policy (same algorithm and robot; a run directory or "
        "pretrained:NAME), e.g. on a task env",
    )
    train.add_argument(
        "--init-checkpoint",
        metavar="NAME",
        help="the --init-from run's checkpoint: last, decoupled or an iteration (default: last)",
    )
    train.add_argument(
        "--freeze",
        type=arguments.name_list(None),
        metavar="BRANCH[,BRANCH...]",
        help="branches of the --init-from policy that do not change",
    )
    train.add_argument(
        "--reinit",
        type=arguments.name_list(None),
        metavar="BRANCH[,BRANCH...]",
        help="branches of the --init-from policy that start afresh",
    )
    train.add_argument(
        "--reinit-std",
        type=float,
        metavar="X",
        help="the --reinit branches' action std at the start (default: ppo.init_std); small "
        "for arms that hold an object",
    )
    train.set_defaults(run=run)


def run(args: argparse.Namespace) -> None:
    """Trains demos, ppo or mappo; writes a run directory."""
    from mademos.config import parse_assignment
    from mademos.training.distributed import Group
    from mademos.training.run_dir import RunDir
    from mademos.training.trainer import Trainer, pick_device

    assignments = dict(parse_assignment(text) for text in args.set)
    flags = arguments.run_flags(args)
    if args.resume:
        run_dir = Path(args.resume)
        config, resume = _resumed_config(run_dir, args, flags, assignments)
    else:
        config = new_config(args, flags, assignments)
        stamp = time.strftime("%Y%m%d-%H%M%S")
        run_dir = Path(
            args.run_dir or f"runs/{env_label(config)}-{config.algo}-s{config.runner.seed}-{stamp}"
        )
        if not RunDir(run_dir).is_empty():
            raise MademosError(
                f"run directory {run_dir} is not empty; use --resume {run_dir} to continue it"
            )
        resume = False
    # under torchrun every process trains into rank 0's run directory
    group = Group.from_environment(pick_device(config.runner.device).type)
    run_dir = group.broadcast_object(run_dir)
    try:
        trainer = Trainer(config, run_dir, resume=resume, group=group)
        _train(args, trainer, run_dir, quiet=not group.is_main)
    finally:
        group.close()


def _train(args: argparse.Namespace, trainer, run_dir: Path, quiet: bool) -> None:
    """Runs a built trainer to its end or a stop request, telling the user how it went (rank 0
    of several processes alone speaks)."""
    config = trainer.config
    if quiet:
        try:
            trainer.train()
        finally:
            trainer.close()
        return
    if trainer.iteration >= trainer.iterations:
        trainer.close()
        print(
            f"mademos: {run_dir} is finished ({trainer.env_steps:,} steps); "
            f"--resume {run_dir} --steps N trains it on to N steps",
            file=sys.stderr,
        )
        print(run_dir)
        return
    if args.urdf is not None and not args.resume:
        print(
            f"mademos: {args.urdf} has no reference gait: its style reward is gait_pose, holding "
            "its standing pose (gait_contact is off)",
            file=sys.stderr,
        )
    try:
        print(
            f"mademos: training {config.algo} on {config.env_name} with "
            f"{config.runner.num_envs} robots{processes(trainer)} for "
            f"{steps_said(trainer)} -> {run_dir}",
            file=sys.stderr,
        )
        trainer.train()
    except KeyboardInterrupt:
        print(
            f"mademos: stopped at once; the last checkpoint is kept, continue with --resume "
            f"{run_dir}",
            file=sys.stderr,
        )
        raise SystemExit(130) from None
    finally:
        trainer.close()
    if trainer.stopped:
        print(
            f"mademos: stopped at iteration {trainer.iteration} with a checkpoint; continue "
            f"with --resume {run_dir}",
            file=sys.stderr,
        )
        raise SystemExit(130)
    if args.video:
        from mademos.workflows.video import render_run

        render_run(run_dir, run_dir / "plots" / "policy.gif", seconds=args.video, fps=12)
    print(run_dir)


def steps_said(trainer) -> str:
    """The steps the run trains: whole iterations, so `total_steps` rounded up, and said so."""
    asked, trained = trainer.config.runner.total_steps, trainer.iterations * trainer.batch_steps
    rounded = f" ({asked:,} rounded up to whole iterations)" if trained != asked else ""
    return f"{trained:,} steps{rounded}"


def processes(trainer) -> str:
    """' in each of K processes' for a data-parallel run, else nothing."""
    world = trainer.group.world_size
    return f" in each of {world} processes" if world > 1 else ""


def new_config(args: argparse.Namespace, flags: dict, assignments: dict):
    from mademos.envs.registry import CUSTOM
    from mademos.training import train_config

    env = args.env or (CUSTOM if args.urdf is not None else None)
    return train_config.resolve(args.algo, env, args.config, flags, assignments)


def env_label(config) -> str:
    """The env's short name for run directories: a registered name, or an env file's stem."""
    return Path(config.env_name).stem


def _resumed_config(run_dir: Path, args: argparse.Namespace, flags: dict, assignments: dict):
    """The config of the run in `run_dir` with the new flags and `--set` values, and whether
    there is a checkpoint to resume from (a run stopped before its first save starts again)."""
    from mademos.training import train_config
    from mademos.training.run_dir import RunDir

    files = RunDir(run_dir)
    files.require("--resume")
    config = train_config.from_record(files.read_config(), where=str(files.config_path))
    given_env = ("env", args.env, config.env_name)
    for name, given, kept in (given_env, ("algo", args.algo, config.algo)):
        if given is not None and given != kept:
            raise MademosError(
                f"--resume {run_dir} is a {kept} run, but --{name} {given} was given"
            )
    if args.num_envs is not None and args.num_envs != config.runner.num_envs:
        raise MademosError(
            f"--resume {run_dir}: a run resumes with the {config.runner.num_envs} robots it was "
            f"started with, not --num-envs {args.num_envs}"
        )
    resumed = train_config.resumed(config, flags, assignments)
    _say_what_changes(run_dir, config, resumed)
    config = resumed
    if files.has_checkpoint():
        return config, True
    print(
        f"mademos: {run_dir} stopped before its first checkpoint; starting it again",
        file=sys.stderr,
    )
    files.forget_unsaved_start()
    return config, False


# settings that change how far or how visibly a run trains, not what it learns
UNCHANGING = ("runner.total_steps", "runner.progress", "runner.logger")


def _say_what_changes(run_dir: Path, kept, resumed) -> None:
    """Tells the user which recorded settings a `--resume ... --set` changes: from there on
    the run is no longer the one it started as (config.yaml records the new values)."""
    from mademos.config import difference, dotted, to_dict

    before = dotted(to_dict(kept))
    changed = {
        key: value
        for key, value in dotted(difference(to_dict(resumed), to_dict(kept))).items()
        if key not in UNCHANGING
    }
    if changed:
        said = ", ".join(
            f"{key} {before.get(key)!r} -> {value!r}" for key, value in changed.items()
        )
        print(
            f"mademos: {run_dir} resumes with changed settings ({said}); from here on it is "
            "not the run it started as, and its config.yaml records the new values",
            file=sys.stderr,
        )
