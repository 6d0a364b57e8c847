"""`mademos bench`: throughput of the physics, the envs and training."""

from __future__ import annotations

import argparse

from mademos.algos.names import NAMES
from mademos.benchmarking import DEFAULT_ENVS, DEFAULT_SIZES
from mademos.commands import arguments


def add(commands: argparse._SubParsersAction) -> None:
    bench = commands.add_parser(
        "bench",
        formatter_class=arguments.DefaultsShown,
        help="measure raw physics vs env step throughput",
    )
    bench.add_argument(
        "--envs",
        type=arguments.name_list(None),
        default=list(DEFAULT_ENVS),
        metavar="ENV[,ENV...]",
        help="registered env names",
    )
    bench.add_argument(
        "--num-envs",
        type=arguments.number_list(int),
        metavar="N[,N...]",
        help=f"batch sizes (default: {','.join(map(str, DEFAULT_SIZES))}; with --train the "
        "training default)",
    )
    bench.add_argument(
        "--threads", type=arguments.positive_int, default=2, help="physics worker threads"
    )
    bench.add_argument("--seconds", type=float, default=3.0, help="measuring time per figure")
    arguments.add_json_argument(bench, "a table (one object per env and size)")
    bench.add_argument(
        "--pettingzoo", action="store_true", help="measure the single-robot PettingZoo env instead"
    )
    bench.add_argument(
        "--train",
        type=arguments.name_list(NAMES),
        metavar="ALGO[,ALGO...]",
        help="measure training throughput (whole iterations) of demos, ppo and/or mappo "
        "against env-only stepping, in alternation",
    )
    bench.add_argument(
        "--rounds",
        type=arguments.positive_int,
        default=5,
        help="with --train: alternations measured",
    )
    arguments.add_set_argument(bench)
    bench.set_defaults(run=run)


def run(args: argparse.Namespace) -> None:
    """Prints raw physics vs env step throughput per env and batch size."""
    from mademos.benchmarking import env_steps as bench
    from mademos.envs.registry import load_env_dict

    for name in args.envs:
        load_env_dict(name)  # fail on an unknown env before measuring anything
    if args.pettingzoo:
        rates = [
            {"env": name, "parallel_env_steps_per_s": bench.bench_parallel_env(name, args.seconds)}
            for name in args.envs
        ]
        arguments.print_result(args, rates, _rates_table)
        return
    if args.train:
        from mademos.benchmarking import training as train_bench
        from mademos.config import parse_assignment
        from mademos.training import train_config

        assignments = dict(parse_assignment(text) for text in args.set)
        sizes = args.num_envs or [train_config.RunnerConfig().num_envs]
        trained = train_bench.run(args.train, args.envs, sizes, args.rounds, assignments)
        table = train_bench.format_table(trained)
        arguments.print_result(args, [r.as_dict() for r in trained], lambda _: table)
        return
    sizes = args.num_envs or bench.DEFAULT_SIZES
    results = bench.run(args.envs, sizes, args.threads, args.seconds)
    table = bench.format_table(results)
    arguments.print_result(args, [r.as_dict() for r in results], lambda _: table)


def _rates_table(rates: list[dict]) -> str:
    return "\n".join(
        f"{r['env']:<22} single-robot PettingZoo env: {r['parallel_env_steps_per_s']:,.0f} steps/s"
        for r in rates
    )
