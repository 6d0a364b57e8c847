"""`mademos export`: a run's policy as a torch.export program, ONNX or TorchScript."""

from __future__ import annotations

import argparse

from mademos.commands import arguments


def add(commands: argparse._SubParsersAction) -> None:
    exporting = commands.add_parser(
        "export",
        formatter_class=arguments.DefaultsShown,
        help="a run's policy as torch.export, ONNX or TorchScript (RUN/export/policy-last.pt2 "
        "and one per branch)",
    )
    arguments.add_run_argument(exporting)
    arguments.add_checkpoint_argument(exporting)
    exporting.add_argument(
        "--format",
        choices=["pt2", "onnx", "torchscript"],
        default="pt2",
        help="pt2: torch.export (load with torch.export.load(PATH).module()); onnx (input obs, "
        "output action); torchscript (.pt, deprecated by torch, for libtorch deployments)",
    )
    exporting.add_argument(
        "--out", metavar="DIR", help="the folder to write into (default: RUN/export)"
    )
    exporting.set_defaults(run=run)


def run(args: argparse.Namespace) -> None:
    """Writes a run's policy (and its branch policies) into RUN/export/ or --out."""
    from mademos.workflows.policy_export import export_run

    for path in export_run(args.run_dir, args.checkpoint, args.format, args.out):
        print(path)
