"""The `mademos` command. Every bad input ends with one message on stderr and exit status 2."""

from __future__ import annotations

import argparse
import json
import re
import sys
import time
import warnings
from collections.abc import Sequence
from importlib.metadata import version
from pathlib import Path
from typing import Any

from mademos import envs
from mademos.algos.registry import ALGORITHMS
from mademos.config import set_dotted, to_dict
from mademos.errors import MademosError
from mademos.robot import Robot

EXIT_BAD_INPUT = 2


def branches_command(args: argparse.Namespace) -> None:
    """Prints a robot's kinematic tree and its branches (or JSON with --json)."""
    robot = Robot.resolve(args.robot)
    if args.json:
        print(
            json.dumps(
                {
                    "robot": robot.name,
                    "motors": list(robot.motors),
                    "branches": {name: list(joints) for name, joints in robot.branches.items()},
                },
                indent=2,
            )
        )
        return
    counts = f"{robot.num_motors} motors, {len(robot.branches)} branches"
    print(f"robot {robot.name}: {counts} ({robot.path})")
    print("\nkinematic tree:")
    for line in robot.tree_lines():
        print("  " + line)
    width = max(len(name) for name in robot.branches)
    print("\nbranches:")
    for name, joints in robot.branches.items():
        print(f"  {name:<{width}}  {len(joints):>2}  {', '.join(joints)}")


def train_command(args: argparse.Namespace) -> None:
    """Trains demos, ppo or mappo; writes a run directory."""
    from mademos.config import parse_assignment
    from mademos.training.distributed import Group
    from mademos.training.run_dir import RunDir
    from mademos.training.trainer import Trainer, pick_device

    assignments = dict(parse_assignment(text) for text in args.set)
    flags = run_flags(args)
    if args.resume:
        run_dir = Path(args.resume)
        config, resume = _resumed_config(run_dir, args, flags, assignments)
    else:
        config = _new_config(args, flags, assignments)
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
            f"{config.runner.total_steps:,} steps -> {run_dir}",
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
        from mademos.render import render_run

        render_run(run_dir, run_dir / "plots" / "policy.gif", seconds=args.video, fps=12)
    print(run_dir)


def processes(trainer) -> str:
    """' in each of K processes' for a data-parallel run, else nothing."""
    world = trainer.group.world_size
    return f" in each of {world} processes" if world > 1 else ""


def _new_config(args: argparse.Namespace, flags: dict, assignments: dict):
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
    from mademos.config import build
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
    data = set_dotted(to_dict(config), {k: v for k, v in flags.items() if v is not None})
    config = build(train_config.TrainConfig, set_dotted(data, assignments), where="config")
    if files.has_checkpoint():
        return config, True
    print(
        f"mademos: {run_dir} stopped before its first checkpoint; starting it again",
        file=sys.stderr,
    )
    files.forget_unsaved_start()
    return config, False


def config_command(args: argparse.Namespace) -> None:
    """Prints the resolved training config as YAML: `--config` accepts it, and a run trained
    from it is the run these flags would train."""
    import yaml

    from mademos.config import parse_assignment

    assignments = dict(parse_assignment(text) for text in args.set)
    config = _new_config(args, run_flags(args), assignments)
    data = to_dict(config)
    data.pop("record")  # written by the run that starts from it
    print(yaml.safe_dump(data, sort_keys=False), end="")


def eval_command(args: argparse.Namespace) -> None:
    """Evaluates a run's deterministic policy for one episode."""
    from mademos.run import evaluate, load_run

    run = load_run(args.run_dir, args.checkpoint)
    broken = malfunction_overrides(args)
    measured = evaluate(
        run,
        num_envs=args.num_envs,
        seed=args.seed,
        terrain_level=args.terrain_level,
        episodes=args.episodes,
        by_term=args.by_term,
        **broken,
    )
    result = {
        "env": run.config.env_name,
        "algo": run.config.algo,
        "checkpoint": args.checkpoint,
        "num_envs": args.num_envs,
        "episodes": args.episodes,
        "seed": args.seed,
        "terrain_level": args.terrain_level,
        "malfunction": broken["malfunctions"][0] if broken else None,
        **measured,
        **run.checkpoint,
    }
    print(
        json.dumps(result, indent=2)
        if args.json
        else "  ".join(
            f"{k}={v:.4g}" if isinstance(v, float) else f"{k}={v}" for k, v in result.items()
        )
    )


def malfunction_overrides(args: argparse.Namespace) -> dict[str, Any]:
    """The env override of `--malfunction KIND --motor A,B | --branch NAME --level X`."""
    if args.malfunction is None:
        if args.motor or args.branch or args.level is not None:
            raise MademosError("--motor, --branch and --level describe a --malfunction")
        return {}
    if args.level is None:
        raise MademosError(f"--malfunction {args.malfunction} needs --level")
    return {"malfunctions": [{**broken_motors(args), "level": args.level}]}


def broken_motors(args: argparse.Namespace) -> dict[str, Any]:
    """The kind and motors (or branch) of `--malfunction KIND --motor A,B | --branch NAME`."""
    if (args.motor is None) == (args.branch is None):
        raise MademosError(f"--malfunction {args.malfunction} needs --motor or --branch (one)")
    return {
        "kind": args.malfunction,
        "motors": args.motor.split(",") if args.motor else [],
        "branch": args.branch,
    }


def compare_command(args: argparse.Namespace) -> None:
    """Trains the missing runs of algorithms x seeds on one env; curves and a table."""
    from mademos.compare import compare, output_path
    from mademos.config import parse_assignment

    assignments = dict(parse_assignment(text) for text in args.set)
    flags = {"runner.total_steps": args.steps, "runner.num_envs": args.num_envs}
    markdown = compare(
        args.env,
        args.algos,
        args.seeds,
        args.out,
        flags={k: v for k, v in flags.items() if v is not None},
        assignments=assignments,
        num_envs=args.eval_envs,
        episodes=args.episodes,
    )
    print(markdown, end="")
    table, curves = (
        output_path(Path(args.out), args.env, n) for n in ("comparison.md", "learning_curves.png")
    )
    print(f"written: {table}, {curves}")


def robustness_command(args: argparse.Namespace) -> None:
    """Sweeps a malfunction's level over runs of one env; writes a CSV and a plot."""
    from mademos.robustness import sweep

    rows = sweep(
        args.runs,
        broken_motors(args),
        args.levels,
        args.out,
        num_envs=args.num_envs,
        episodes=args.episodes,
        seed=args.seed,
    )
    for row in rows:
        print(
            f"{row['label']:<16} {row['run']:<36} level {row['level']:<6g} "
            f"return {row['episode_return']:8.2f}  velocity {row['forward_velocity']:6.3f}  "
            f"upright {row['survival_rate']:.2f}"
        )
    print(f"written: {Path(args.out) / 'robustness.csv'}, {Path(args.out) / 'robustness.png'}")


def render_command(args: argparse.Namespace) -> None:
    """Writes a video of a run's policy on one robot."""
    from mademos.render import render_run

    frames = render_run(
        args.run_dir,
        args.out,
        args.checkpoint,
        args.seconds,
        args.fps,
        args.seed,
        args.task,
        args.robots,
        not args.no_overlay,
        **malfunction_overrides(args),
    )
    print(f"{args.out}: {frames} frames")


def transfer_command(args: argparse.Namespace) -> None:
    """Evaluates a run's branches on a task, the task's controller driving the holding arms."""
    from mademos.training.run_dir import RunDir
    from mademos.transfer import summary_rows, transfer

    result = transfer(
        args.run_dir, args.task, args.checkpoint, args.episodes, args.num_envs, args.seed
    )
    if args.json:
        print(json.dumps(result, indent=2))
        return
    width = max(len(label) for label, _ in summary_rows(result))
    for label, value in summary_rows(result):
        print(f"{label:<{width}}  {value}")
    print(f"written: {RunDir(args.run_dir).transfer_path(args.task, args.checkpoint)}")


def export_command(args: argparse.Namespace) -> None:
    """Writes a run's policy (and its branch policies) as TorchScript or ONNX into RUN/export/."""
    from mademos.export import export_run

    for path in export_run(args.run_dir, args.checkpoint, args.format):
        print(path)


def decouple_command(args: argparse.Namespace) -> None:
    """Decouples a demos run and prints its independent subsets."""
    from mademos.decoupling import decouple_run

    record = decouple_run(
        args.run_dir,
        args.eta,
        args.eta_motor,
        args.num_envs,
        args.steps,
        args.seed,
        criterion=args.criterion,
        max_loss=args.max_loss,
        cut=args.cut,
        keep=args.keep,
    )
    if args.json:
        print(json.dumps(record, indent=2))
        return
    for cost in record["connection_costs"] or []:
        print(
            f"  {cost['from']}->{cost['to']}: cut alone, the return drops by "
            f"{cost['return_lost']:.3f} ± {cost['return_lost_ci95']:.3f} "
            f"({100 * cost['fraction_lost']:.1f}%)"
        )
    rule = f"eta {record['eta']}" if record["rule"] == "strength" else record["rule"]
    print(
        f"{rule}: removed {len(record['removed'])} of "
        f"{len(record['branches']) * (len(record['branches']) - 1)} branch connections"
        + (
            f" and {len(record['removed_motors'])} shared-motor outputs"
            if record["eta_motor"]
            else ""
        )
    )
    for number, subset in enumerate(record["subsets"], start=1):
        print(f"  subset {number}: {', '.join(subset)}")
    print(f"written: {Path(args.run_dir) / 'checkpoints' / 'decoupled.pt'}")


def plot_command(args: argparse.Namespace) -> None:
    """Learning curves of several runs on the same axes."""
    from mademos.training.plots import learning_curve, read_metrics
    from mademos.training.run_dir import RunDir

    runs = {}
    for run_dir in map(RunDir, args.runs):
        run_dir.require("plot")
        if not run_dir.metrics_path.is_file():
            raise MademosError(f"plot {run_dir.path}: no metrics.csv yet")
        label = f"{run_dir.read_config().get('algo')} ({run_dir.path.name})"
        runs[label] = read_metrics(run_dir.metrics_path)
    learning_curve(runs, Path(args.out), title=args.title)
    print(args.out)


def bench_command(args: argparse.Namespace) -> None:
    """Prints raw physics vs env step throughput per env and batch size."""
    from mademos import bench

    for name in args.envs:
        envs.registry.load_env_dict(name)  # fail on an unknown env before measuring anything
    if args.pettingzoo:
        rates = {name: bench.bench_parallel_env(name, args.seconds) for name in args.envs}
        if args.json:
            print(json.dumps([{"env": n, "parallel_env_steps_per_s": r} for n, r in rates.items()]))
        else:
            for name, rate in rates.items():
                print(f"{name:<22} single-robot PettingZoo env: {rate:,.0f} steps/s")
        return
    if args.train:
        from mademos import train_bench
        from mademos.config import parse_assignment
        from mademos.training import train_config

        assignments = dict(parse_assignment(text) for text in args.set)
        sizes = args.num_envs or [train_config.RunnerConfig().num_envs]
        trained = train_bench.run(args.train, args.envs, sizes, args.rounds, assignments)
        if args.json:
            print(json.dumps([r.as_dict() for r in trained], indent=2))
        else:
            print(train_bench.format_table(trained))
        return
    sizes = args.num_envs or bench.DEFAULT_SIZES
    results = bench.run(args.envs, sizes, args.threads, args.seconds)
    if args.json:
        print(json.dumps([r.as_dict() for r in results], indent=2))
    else:
        print(bench.format_table(results))


def add_set_argument(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="override one training config value, e.g. ppo.learning_rate=1e-3 (repeatable)",
    )


def add_checkpoint_argument(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--checkpoint",
        default="last",
        help="last, an iteration number, or decoupled (after mademos decouple)",
    )


def add_malfunction_arguments(parser: argparse.ArgumentParser, sweep: bool = False) -> None:
    """A broken motor during evaluation: `--malfunction KIND --motor A,B | --branch NAME`
    and `--level X` (or, for a sweep, `--levels X,Y,...`)."""
    parser.add_argument(
        "--malfunction",
        choices=["noise", "stuck"],
        required=sweep,
        help="noise: Gaussian noise of std LEVEL on the motors' observed position and velocity; "
        "stuck: the motors held at LEVEL rad from their standing pose",
    )
    parser.add_argument("--motor", metavar="JOINT[,JOINT...]", help="the broken motors")
    parser.add_argument("--branch", metavar="NAME", help="or every motor of this branch")
    if sweep:
        parser.add_argument(
            "--levels",
            type=number_list(float),
            required=True,
            metavar="X,Y,...",
            help="the levels swept: noise stds, or stuck offsets [rad]",
        )
    else:
        parser.add_argument(
            "--level", type=float, help="the noise's std, or the stuck offset [rad]"
        )


def add_run_arguments(parser: argparse.ArgumentParser) -> None:
    """What to train: the arguments `train` and `config` share."""
    parser.add_argument(
        "--algo",
        choices=list(ALGORITHMS),
        help="; ".join(a.summary for a in ALGORITHMS.values()) + " (default: demos)",
    )
    parser.add_argument(
        "--env",
        help="a registered env (default: humanoid_terrain; with --urdf: terrain, the default "
        "terrain env)",
    )
    parser.add_argument(
        "--urdf",
        metavar="PATH",
        help="train this robot instead of the env's own (its gait, feet and contact links are "
        "dropped: they name the other robot's joints)",
    )
    parser.add_argument("--num-envs", type=positive_int, help="robots simulated together")
    parser.add_argument("--steps", type=positive_int, help="total environment steps")
    parser.add_argument(
        "--seed", type=int, help="seeds the env, torch and minibatch order (default: 0)"
    )
    parser.add_argument(
        "--config", help="a YAML file of config values (what `mademos config` prints)"
    )
    add_set_argument(parser)


def run_flags(args: argparse.Namespace) -> dict:
    """The config values the flags give (None: not given)."""
    flags = {
        "runner.num_envs": args.num_envs,
        "runner.total_steps": args.steps,
        "runner.seed": args.seed,
        "runner.logger": getattr(args, "logger", None),
        "init.from_run": _absolute(getattr(args, "init_from", None)),
        "init.checkpoint": getattr(args, "init_checkpoint", None),
        "init.freeze": getattr(args, "freeze", None),
        "init.reinit": getattr(args, "reinit", None),
        "init.reinit_std": getattr(args, "reinit_std", None),
    }
    if args.urdf is not None:
        flags["env.robot"] = str(Path(args.urdf).resolve())
    return flags


def _absolute(path: str | None) -> str | None:
    """A path that still names the same file when a run is resumed from elsewhere."""
    return None if path is None else str(Path(path).resolve())


def envs_command(args: argparse.Namespace) -> None:
    """Lists the registered envs: robot, ground, branches and the agents' sizes."""
    from mademos.envs.observations import ObservationLayout
    from mademos.envs.registry import env_config, registered

    rows = []
    for name in registered():
        config = env_config(name)
        robot = Robot.resolve(config.robot, branches=config.branches, feet=config.feet)
        layout = ObservationLayout(
            robot.motors, robot.branches, config.commands.random, config.last_action != "none"
        )
        rows.append(
            {
                "env": name,
                "robot": config.robot,
                "terrain": config.terrain is not None,
                "motors": robot.num_motors,
                "global_obs": layout.global_dim,
                "branches": {
                    branch: {"obs": len(layout.branch_index[branch]), "motors": len(joints)}
                    for branch, joints in robot.branches.items()
                },
            }
        )
    if args.json:
        print(json.dumps(rows, indent=2))
        return
    print(
        f"{'env':<24} {'robot':<14} {'ground':<8} {'motors':>6} {'obs':>4}  branches (obs/motors)"
    )
    for row in rows:
        branches = ", ".join(f"{b} {s['obs']}/{s['motors']}" for b, s in row["branches"].items())
        ground = "terrain" if row["terrain"] else "flat"
        print(
            f"{row['env']:<24} {row['robot']:<14} {ground:<8} {row['motors']:>6} "
            f"{row['global_obs']:>4}  {branches}"
        )
    print("\nterrain: any URDF on the default terrain env (mademos train --urdf PATH)")


class DefaultsShown(argparse.HelpFormatter):
    """Help that ends with the default of every option that has one (and does not say it)."""

    def _get_help_string(self, action: argparse.Action) -> str:
        text = action.help or ""
        default = action.default
        if default in (None, False, [], argparse.SUPPRESS) or "default" in text:
            return text
        shown = ",".join(map(str, default)) if isinstance(default, list) else default
        return f"{text} (default: {shown})"


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="mademos", description=__doc__, formatter_class=DefaultsShown
    )
    parser.add_argument("--version", action="version", version=f"mademos {version('mademos')}")
    commands = parser.add_subparsers(dest="command", required=True)
    listing = commands.add_parser(
        "envs", formatter_class=DefaultsShown, help="list the registered envs and their agents"
    )
    listing.add_argument("--json", action="store_true", help="print JSON instead of a table")
    listing.set_defaults(run=envs_command)
    branches = commands.add_parser(
        "branches", formatter_class=DefaultsShown, help="show a robot's kinematic tree and branches"
    )
    branches.add_argument(
        "robot", help="a bundled robot (quadruped, humanoid, quadruped_arm) or a URDF path"
    )
    branches.add_argument("--json", action="store_true", help="print JSON instead of a table")
    branches.set_defaults(run=branches_command)

    train = commands.add_parser(
        "train", formatter_class=DefaultsShown, help="train demos, ppo or mappo on an env"
    )
    add_run_arguments(train)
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
        type=lambda text: ",".join(name_list(["none", "csv", "wandb", "tensorboard"])(text)),
        metavar="NAME[,NAME...]",
        help="where metrics go besides metrics.csv: none, or wandb and/or tensorboard "
        "(default: none; wandb is offline without an account)",
    )
    train.add_argument("--resume", metavar="RUN_DIR", help="continue a stopped run")
    train.add_argument(
        "--init-from",
        metavar="RUN_DIR",
        help="start from this run's policy (same algorithm and robot), e.g. on a task env",
    )
    train.add_argument(
        "--init-checkpoint",
        metavar="NAME",
        help="the --init-from run's checkpoint: last, decoupled or an iteration (default: last)",
    )
    train.add_argument(
        "--freeze",
        type=name_list(None),
        metavar="BRANCH[,BRANCH...]",
        help="branches of the --init-from policy that do not change",
    )
    train.add_argument(
        "--reinit",
        type=name_list(None),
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
    train.set_defaults(run=train_command)

    config = commands.add_parser(
        "config",
        formatter_class=DefaultsShown,
        help="print the resolved training config as YAML (for --config)",
    )
    add_run_arguments(config)
    config.set_defaults(run=config_command)

    evaluation = commands.add_parser(
        "eval", formatter_class=DefaultsShown, help="evaluate a run's policy for one episode"
    )
    evaluation.add_argument("run_dir")
    add_checkpoint_argument(evaluation)
    evaluation.add_argument(
        "--num-envs", type=positive_int, default=64, help="robots evaluated together"
    )
    evaluation.add_argument("--seed", type=int, default=1, help="episode k resets with SEED + k")
    evaluation.add_argument(
        "--terrain-level",
        type=int,
        metavar="ROW",
        help="start every robot on this terrain row (default: the curriculum's starting rows)",
    )
    evaluation.add_argument(
        "--episodes", type=positive_int, default=1, help="episodes of all robots"
    )
    add_malfunction_arguments(evaluation)
    evaluation.add_argument(
        "--by-term", action="store_true", help="also the return of each reward term"
    )
    evaluation.add_argument("--json", action="store_true", help="print the report as JSON")
    evaluation.set_defaults(run=eval_command)

    decoupling = commands.add_parser(
        "decouple",
        formatter_class=DefaultsShown,
        help="cut a demos run's weak connections; find its independent subsets",
    )
    decoupling.add_argument("run_dir")
    decoupling.add_argument(
        "--eta",
        type=float,
        help="remove connection i -> j where C_ij / C_jj < ETA (default: the run's "
        "connection_threshold, the paper's 0.04)",
    )
    decoupling.add_argument(
        "--eta-motor",
        type=float,
        metavar="ETA",
        help="also remove branch i's output on a motor several branches share where "
        "S_im / sum_k S_km < ETA (the paper's motor level)",
    )
    decoupling.add_argument(
        "--criterion",
        choices=["strength", "ablation"],
        default="strength",
        help="strength: the paper's C_ij / C_jj < ETA; ablation: cut each connection whose "
        "removal alone costs less than --max-loss of the return (one evaluation per connection)",
    )
    decoupling.add_argument(
        "--max-loss",
        type=float,
        default=0.01,
        metavar="FRACTION",
        help="the ablation criterion's largest cost of one cut, as a fraction of the return",
    )
    by_hand = decoupling.add_mutually_exclusive_group()
    by_hand.add_argument(
        "--cut", metavar="A->B,...", help="cut exactly these connections (no criterion)"
    )
    by_hand.add_argument(
        "--keep",
        metavar="A->B,...",
        help="keep only these connections between branches and cut every other ('' cuts all)",
    )
    decoupling.add_argument("--num-envs", type=positive_int, default=64, help="robots measured")
    decoupling.add_argument(
        "--steps", type=positive_int, help="control steps measured (default: one episode)"
    )
    decoupling.add_argument("--seed", type=int, default=1, help="seed of the measured rollouts")
    decoupling.add_argument("--json", action="store_true", help="print the record as JSON")
    decoupling.set_defaults(run=decouple_command)

    rendering = commands.add_parser(
        "render",
        formatter_class=DefaultsShown,
        help="a video of a run's policy, one camera per robot (GIF, or mp4 with imageio[ffmpeg])",
    )
    rendering.add_argument("run_dir")
    rendering.add_argument("--out", required=True, help="FILE.gif or FILE.mp4")
    add_checkpoint_argument(rendering)
    rendering.add_argument("--seconds", type=float, default=10.0, help="length of the video")
    rendering.add_argument("--fps", type=positive_int, default=25, help="frames per second")
    rendering.add_argument("--seed", type=int, default=1, help="the first episode's seed")
    rendering.add_argument(
        "--task", help="carry a task's object (humanoid_move_box, ...), as `transfer` does"
    )
    rendering.add_argument(
        "--robots", type=positive_int, default=1, help="robots shown, each its own camera, tiled"
    )
    rendering.add_argument(
        "--no-overlay", action="store_true", help="leave out the velocity and command text"
    )
    add_malfunction_arguments(rendering)
    rendering.set_defaults(run=render_command)

    transferring = commands.add_parser(
        "transfer",
        formatter_class=DefaultsShown,
        help="a run's branches walk while a task's controller holds an object (move box, ...)",
    )
    transferring.add_argument("run_dir")
    transferring.add_argument(
        "--task",
        required=True,
        help="a task env: humanoid_move_box, humanoid_move_stick, humanoid_hold_cup (or _flat)",
    )
    add_checkpoint_argument(transferring)
    transferring.add_argument(
        "--num-envs", type=positive_int, default=64, help="robots evaluated together"
    )
    transferring.add_argument(
        "--episodes", type=positive_int, default=1, help="episodes of all robots"
    )
    transferring.add_argument("--seed", type=int, default=1, help="episode k resets with SEED + k")
    transferring.add_argument("--json", action="store_true", help="print the result as JSON")
    transferring.set_defaults(run=transfer_command)

    exporting = commands.add_parser(
        "export",
        formatter_class=DefaultsShown,
        help="a run's policy as TorchScript or ONNX (RUN/export/policy.pt and one per branch)",
    )
    exporting.add_argument("run_dir")
    add_checkpoint_argument(exporting)
    exporting.add_argument(
        "--format",
        choices=["torchscript", "onnx"],
        default="torchscript",
        help="TorchScript (.pt) or ONNX (.onnx, input obs, output action)",
    )
    exporting.set_defaults(run=export_command)

    comparison = commands.add_parser(
        "compare",
        formatter_class=DefaultsShown,
        help="train algorithms x seeds on one env (reusing runs); curves and a table",
    )
    comparison.add_argument("--env", required=True, help="a registered env")
    comparison.add_argument(
        "--algos",
        type=name_list(ALGORITHMS),
        default=list(ALGORITHMS),
        metavar="A,B,...",
        help="algorithms compared",
    )
    comparison.add_argument(
        "--seeds", type=number_list(int), default=[0, 1, 2], metavar="0,1,2", help="seeds of each"
    )
    comparison.add_argument("--steps", type=positive_int, help="env steps per run")
    comparison.add_argument("--num-envs", type=positive_int, help="robots per training run")
    comparison.add_argument(
        "--eval-envs", type=positive_int, default=64, help="robots per evaluation"
    )
    comparison.add_argument(
        "--episodes", type=positive_int, default=1, help="evaluation episodes of all robots"
    )
    comparison.add_argument("--out", required=True, help="the runs' directory (reused)")
    add_set_argument(comparison)
    comparison.set_defaults(run=compare_command)

    robustness = commands.add_parser(
        "robustness",
        formatter_class=DefaultsShown,
        help="sweep a broken motor's level over runs of one env (CSV and plot)",
    )
    robustness.add_argument("runs", nargs="+", help="run directories of one env")
    add_malfunction_arguments(robustness, sweep=True)
    # Python < 3.13 takes `--levels -0.4,0,0.4` for an option, as the list is no plain number
    robustness._negative_number_matcher = re.compile(r"^-\.?\d")
    robustness.add_argument(
        "--num-envs", type=positive_int, default=64, help="robots per evaluation"
    )
    robustness.add_argument(
        "--episodes", type=positive_int, default=1, help="episodes of all robots per level"
    )
    robustness.add_argument("--seed", type=int, default=1, help="episode k resets with SEED + k")
    robustness.add_argument("--out", required=True, help="directory for robustness.csv/.png")
    robustness.set_defaults(run=robustness_command)

    plot = commands.add_parser(
        "plot",
        formatter_class=DefaultsShown,
        help="learning curves of several runs on the same axes",
    )
    plot.add_argument("runs", nargs="+", help="run directories")
    plot.add_argument("--out", default="learning_curves.png", help="image file to write")
    plot.add_argument("--title", default="", help="figure title")
    plot.set_defaults(run=plot_command)

    from mademos.bench import DEFAULT_ENVS, DEFAULT_SIZES

    bench = commands.add_parser(
        "bench", formatter_class=DefaultsShown, help="measure raw physics vs env step throughput"
    )
    bench.add_argument("--envs", nargs="+", default=list(DEFAULT_ENVS), help="registered env names")
    bench.add_argument(
        "--num-envs",
        nargs="+",
        type=positive_int,
        help=f"batch sizes (default: {' '.join(map(str, DEFAULT_SIZES))}; with --train the "
        "training default)",
    )
    bench.add_argument("--threads", type=positive_int, default=2, help="physics worker threads")
    bench.add_argument("--seconds", type=float, default=3.0, help="measuring time per figure")
    bench.add_argument(
        "--json", action="store_true", help="print JSON, one object per env and size"
    )
    bench.add_argument(
        "--pettingzoo", action="store_true", help="measure the single-robot PettingZoo env instead"
    )
    bench.add_argument(
        "--train",
        nargs="+",
        choices=list(ALGORITHMS),
        metavar="ALGO",
        help="measure training throughput (whole iterations) of demos, ppo and/or mappo "
        "against env-only stepping, in alternation",
    )
    bench.add_argument(
        "--rounds", type=positive_int, default=5, help="with --train: alternations measured"
    )
    add_set_argument(bench)
    bench.set_defaults(run=bench_command)
    return parser


def name_list(choices) -> Any:
    """An argparse type: names separated by commas, each one of `choices` (None: any)."""

    def parse(text: str) -> list[str]:
        names = [part.strip() for part in text.split(",") if part.strip()]
        if not names:
            raise argparse.ArgumentTypeError("empty list")
        unknown = [n for n in names if choices is not None and n not in choices]
        if unknown:
            raise argparse.ArgumentTypeError(
                f"unknown {', '.join(unknown)}; choose from {', '.join(choices)}"
            )
        return names

    return parse


def number_list(kind: type) -> Any:
    """An argparse type: numbers of `kind` (int, float) separated by commas."""

    def parse(text: str) -> list:
        try:
            return [kind(part) for part in text.split(",") if part.strip()]
        except ValueError:
            raise argparse.ArgumentTypeError(
                f"expected {kind.__name__} values separated by commas, got {text}"
            ) from None

    return parse


def positive_int(text: str) -> int:
    value = int(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected a positive integer, got {text}")
    return value


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("default")
            args.run(args)
    except MademosError as err:
        print(f"mademos: error: {err}", file=sys.stderr)
        return EXIT_BAD_INPUT
    return 0


if __name__ == "__main__":
    sys.exit(main())
