"""`mademos export`: a run's policy as TorchScript or ONNX."""

from __future__ import annotations

import argparse

from mademos.commands import arguments


def add(commands: argparse._SubParsersAction) -> None:
    exporting = commands.add_parser(
        "export",
        formatter_class=arguments.DefaultsShown,
        help="a run's policy as TorchScript or ONNX (RUN/export/policy.pt and one per branch)",
    )
    exporting.add_argument("run_dir", help="a run directory (what mademos train wrote)")
    arguments.add_checkpoint_argument(exporting)
    exporting.add_argument(
        "--format",
        choices=["torchscript", "onnx"],
        default="torchscript",
        help="TorchScript (.pt) or ONNX (.onnx, input obs, output action)",
    )
    exporting.set_defaults(run=run)


def run(args: argparse.Namespace) -> None:
    """Writes a run's policy (and its branch policies) as TorchScript or ONNX into RUN/export/."""
    from mademos.workflows.policy_export import export_run

    for path in export_run(args.run_dir, args.checkpoint, args.format):
        print(path)
