"""`mademos export`: a run's deterministic policy as a torch.export program, ONNX or
TorchScript, for deployment without mademos (legged_gym users deploy an exported actor the
same way).

It writes RUN/export/policy-CHECKPOINT.pt2 (or .onnx, .pt), global observations [B, D] -> the
robot's action mean [B, n], and, for the branch actors (demos, mappo),
RUN/export/<agent>-CHECKPOINT.pt2: that agent's local observation [B, d_i] -> its action
[B, m_i] in the run's action mode. Each module holds
the observation normalizer's statistics and the DEMOS mask, so it needs nothing but torch (or
an ONNX runtime). ONNX files take the input `obs` and give `action`, any batch size; writing
them needs the onnx and onnxscript packages (the `[interop]` extra).
"""

from __future__ import annotations

import json
import os
import warnings
from pathlib import Path

import torch
from torch import nn

from mademos.algos.ppo import ActorCritic
from mademos.algos.registry import algorithm
from mademos.errors import MademosError
from mademos.loaded_run import LoadedRun, load_run
from mademos.training.atomic import atomic_open


class NormalizedActor(nn.Module):
    """Global observations [B, D] -> action means [B, n]."""

    def __init__(self, actor_critic: ActorCritic):
        super().__init__()
        self.normalizer, self.actor = actor_critic.obs_normalizer, actor_critic.actor

    def forward(self, obs: torch.Tensor) -> torch.Tensor:
        return self.actor(self.normalizer(obs))


class BranchPolicy(nn.Module):
    """One agent's local observation [B, d_i] -> its action [B, m_i]: the observation is put
    at its place in a global one (the rest zero: a branch actor reads its own part only)."""

    def __init__(self, actor_critic: ActorCritic, agent: str, index: torch.Tensor):
        super().__init__()
        self.normalizer, self.actor = actor_critic.obs_normalizer, actor_critic.actor
        self.position = self.actor.agents.index(agent)
        self.register_buffer("index", index.long())
        self.obs_dim = int(self.normalizer.mean.shape[0])

    def forward(self, local: torch.Tensor) -> torch.Tensor:
        full = local.new_zeros(local.shape[0], self.obs_dim).index_copy(1, self.index, local)
        means = self.actor.agent_means(self.normalizer(full))
        return means[self.actor.agents[self.position]]


FORMATS = {"pt2": ".pt2", "onnx": ".onnx", "torchscript": ".pt"}
METADATA = "mademos.json"  # the extra file (or ONNX metadata key) that says what a file holds


def export_run(
    run_dir: str | Path,
    checkpoint: str = "last",
    format: str = "pt2",
    out: str | Path | None = None,
) -> list[Path]:
    """Writes the modules of the run's `checkpoint` into `out` (default RUN/export/) as
    `pt2` (torch.export, `torch.export.load(path).module()`), `onnx` or `torchscript` (which
    torch deprecates; for libtorch deployments that still load it); returns their paths.

    Each file is named for its module and the checkpoint (`policy-decoupled.pt2`,
    `FL_leg-iter150.onnx`), so exports of two checkpoints sit side by side, and carries what
    it holds as JSON (`METADATA`: run, checkpoint, iteration, env steps, algorithm, env,
    input and output)."""
    if format not in FORMATS:
        raise MademosError(f"export: format must be one of {', '.join(FORMATS)}, got '{format}'")
    run = load_run(run_dir, checkpoint)
    folder = Path(run_dir) / "export" if out is None else Path(out)
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as err:
        raise MademosError(f"export: cannot create {folder}: {err.strerror}") from None
    modules: dict[str, nn.Module] = {"policy": NormalizedActor(run.actor_critic)}
    if algorithm(run.config.algo).local_inputs:
        for agent, index in run.observation_index.items():
            modules[agent] = BranchPolicy(run.actor_critic, agent, torch.as_tensor(index))
    tag = f"iter{int(checkpoint)}" if checkpoint.isdigit() else checkpoint
    written = []
    for name, module in modules.items():
        example = torch.zeros(2, _input_size(name, run))  # a batch of 1 would be baked in
        path = folder / f"{name}-{tag}{FORMATS[format]}"
        metadata = json.dumps(_metadata(run, run_dir, checkpoint, name))
        WRITERS[format](module.eval(), example, path, metadata)
        written.append(path)
    return written


def _metadata(run: LoadedRun, run_dir: str | Path, checkpoint: str, name: str) -> dict:
    branch = name != "policy"
    return {
        "mademos_version": run.config.record.mademos_version,
        "run": str(Path(run_dir).resolve()),
        "checkpoint": checkpoint,
        **run.checkpoint,
        "algo": run.config.algo,
        "env": run.config.env_name,
        "module": name,
        "input": f"{name}'s local observation [B, d]" if branch else "global observation [B, D]",
        "output": f"{name}'s action [B, m]" if branch else "the robot's action mean [B, n]",
    }


def _write_pt2(module: nn.Module, example: torch.Tensor, path: Path, metadata: str) -> None:
    """torch.export's program, its batch size free."""
    batch = torch.export.Dim("batch", min=1)
    with torch.no_grad():
        program = torch.export.export(module, (example,), dynamic_shapes=({0: batch},))
    with atomic_open(path, "wb") as handle:
        torch.export.save(program, handle, extra_files={METADATA: metadata})


def _write_torchscript(module: nn.Module, example: torch.Tensor, path: Path, metadata: str) -> None:
    with torch.no_grad():
        traced = torch.jit.trace(module, example, check_trace=False)
    with atomic_open(path, "wb") as handle:
        torch.jit.save(traced, handle, _extra_files={METADATA: metadata})


def _write_onnx(module: nn.Module, example: torch.Tensor, path: Path, metadata: str) -> None:
    """The module as ONNX at `path` (written whole or not at all), its batch size free."""
    try:
        import onnxscript  # noqa: F401  (torch's ONNX exporter needs it)
    except ImportError:
        raise MademosError(
            "export --format onnx needs the onnx and onnxscript packages: pip install onnx "
            "onnxscript (or the [interop] extra)"
        ) from None
    batch = torch.export.Dim("batch", min=1)
    with warnings.catch_warnings():
        # torch's exporter uses its own deprecated pytree API (a FutureWarning per module,
        # raised from copyreg); nothing a user of the file can act on
        warnings.filterwarnings("ignore", message=".*LeafSpec.*", category=FutureWarning)
        program = torch.onnx.export(
            module,
            (example,),
            dynamo=True,
            input_names=["obs"],
            output_names=["action"],
            dynamic_shapes=({0: batch},),
            verbose=False,
        )
    program.model.metadata_props[METADATA] = metadata
    partial = path.with_suffix(".onnx.partial")
    program.save(str(partial))
    os.replace(partial, path)


WRITERS = {"pt2": _write_pt2, "onnx": _write_onnx, "torchscript": _write_torchscript}


def _input_size(name: str, run: LoadedRun) -> int:
    if name == "policy":
        return int(run.actor_critic.obs_normalizer.mean.shape[0])
    return len(run.observation_index[name])
