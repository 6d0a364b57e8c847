"""`mademos decouple`: cut a demos run's connections; its independent subsets."""

from __future__ import annotations

import argparse
from pathlib import Path

from mademos.commands import arguments
from mademos.defaults import EVAL_ROBOTS, EVAL_SEED


def add(commands: argparse._SubParsersAction) -> None:
    decoupling = commands.add_parser(
        "decouple",
        formatter_class=arguments.DefaultsShown,
        help="cut a demos run's weak connections; find its independent subsets",
    )
    arguments.add_run_argument(decoupling)
    decoupling.add_argument(
        "--eta",
        type=float,
        help="remove connection i -> j where C_ij / C_jj < ETA (default: the run's "
        "demos.threshold, the paper's 0.04)",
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
        choices=["strength", "ablation", "joint"],
        default="strength",
        help="strength: the paper's C_ij / C_jj < ETA; ablation: cut each connection whose "
        "removal alone costs less than --max-loss of the return; joint: weakest first, keep "
        "each cut while all the cuts together cost less than --max-loss (both: one evaluation "
        "per connection)",
    )
    decoupling.add_argument(
        "--max-loss",
        type=float,
        default=0.01,
        metavar="FRACTION",
        help="the largest cost of one cut (ablation) or of all the cuts (joint), as a fraction "
        "of the return",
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
    decoupling.add_argument(
        "--num-envs", type=arguments.positive_int, default=EVAL_ROBOTS, help="robots measured"
    )
    decoupling.add_argument(
        "--steps", type=arguments.positive_int, help="control steps measured (default: one episode)"
    )
    decoupling.add_argument(
        "--seed", type=int, default=EVAL_SEED, help="seed of the measured rollouts"
    )
    decoupling.add_argument(
        "--episodes",
        type=arguments.positive_int,
        default=1,
        help="with --criterion ablation or joint: episodes of all robots per evaluation",
    )
    decoupling.add_argument(
        "--p",
        type=float,
        help="measure C with L-p norms of this p (default: the run's demos.p), to compare runs "
        "trained with different p on one scale",
    )
    arguments.add_json_argument(decoupling, "a summary")
    decoupling.set_defaults(run=run)


def run(args: argparse.Namespace) -> None:
    """Decouples a demos run and prints its independent subsets."""
    from mademos.workflows.decouple import decouple_run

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
        p=args.p,
        episodes=args.episodes,
    )
    written = Path(args.run_dir) / "checkpoints" / "decoupled.pt"
    arguments.print_result(args, record, lambda _: _summary(record, written))


def _cost_line(cost: dict) -> str:
    """One ablation entry (cut alone) or joint trial (cut with those kept cut before it)."""
    if "with_cut" in cost:
        trial, verdict = f"cut with {cost['with_cut']} more", ": cut" if cost["cut"] else ": kept"
    else:
        trial, verdict = "cut alone", ""
    return (
        f"  {cost['from']}->{cost['to']}: {trial}, the return drops by "
        f"{cost['return_lost']:.3f} ± {cost['return_lost_ci95']:.3f} "
        f"({100 * cost['fraction_lost']:.1f}%){verdict}"
    )


def _summary(record: dict, written: Path) -> str:
    lines = [_cost_line(cost) for cost in record["connection_costs"] or []]
    rule = f"eta {record['eta']}" if record["rule"] == "strength" else record["rule"]
    lines.append(
        f"{rule}: removed {len(record['removed'])} of "
        f"{len(record['branches']) * (len(record['branches']) - 1)} branch connections"
        + (
            f" and {len(record['removed_motors'])} shared-motor outputs"
            if record["eta_motor"]
            else ""
        )
    )
    lines += [
        f"  subset {number}: {', '.join(subset)}"
        for number, subset in enumerate(record["subsets"], start=1)
    ]
    lines.append(f"written: {written}")
    return "\n".join(lines)
