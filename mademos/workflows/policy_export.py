"""`mademos export`: a run's deterministic policy as TorchScript or ONNX, for deployment
without mademos (legged_gym users deploy a TorchScript or ONNX actor the same way).

It writes RUN/export/policy.pt (or .onnx), global observations [B, D] -> the robot's action
mean [B, n], and, for the branch actors (demos, mappo), RUN/export/<agent>.pt: that agent's
local observation [B, d_i] -> its action [B, m_i] in the run's action mode. Each module holds
the observation normalizer's statistics and the DEMOS mask, so it needs nothing but torch (or
an ONNX runtime). ONNX files take the input `obs` and give `action`, any batch size; writing
them needs the onnx and onnxscript packages (the `[interop]` extra).
"""

from __future__ import annotations

import os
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


FORMATS = {"torchscript": ".pt", "onnx": ".onnx"}


def export_run(
    run_dir: str | Path, checkpoint: str = "last", format: str = "torchscript"
) -> list[Path]:
    """Writes the modules of the run's `checkpoint` into RUN/export/ as `torchscript` (.pt) or
    `onnx` (.onnx); returns their paths."""
    if format not in FORMATS:
        raise MademosError(f"export: format must be one of {', '.join(FORMATS)}, got '{format}'")
    run = load_run(run_dir, checkpoint)
    folder = Path(run_dir) / "export"
    folder.mkdir(exist_ok=True)
    modules: dict[str, nn.Module] = {"policy": NormalizedActor(run.actor_critic)}
    if algorithm(run.config.algo).local_inputs:
        for agent, index in run.observation_index.items():
            modules[agent] = BranchPolicy(run.actor_critic, agent, torch.as_tensor(index))
    written = []
    for name, module in modules.items():
        example = torch.zeros(2, _input_size(name, run))  # a batch of 1 would be baked in
        path = folder / f"{name}{FORMATS[format]}"
        if format == "onnx":
            _write_onnx(module.eval(), example, path)
        else:
            with torch.no_grad():
                traced = torch.jit.trace(module.eval(), example, check_trace=False)
            with atomic_open(path, "wb") as handle:
                torch.jit.save(traced, handle)
        written.append(path)
    return written


def _write_onnx(module: nn.Module, example: torch.Tensor, path: Path) -> None:
    """The module as ONNX at `path` (written whole or not at all), its batch size free."""
    try:
        import onnxscript  # noqa: F401  (torch's ONNX exporter needs it)
    except ImportError:
        raise MademosError(
            "export --format onnx needs the onnx and onnxscript packages: pip install onnx "
            "onnxscript (or the [interop] extra)"
        ) from None
    batch = torch.export.Dim("batch", min=1)
    program = torch.onnx.export(
        module,
        (example,),
        dynamo=True,
        input_names=["obs"],
        output_names=["action"],
        dynamic_shapes=({0: batch},),
        verbose=False,
    )
    partial = path.with_suffix(".onnx.partial")
    program.save(str(partial))
    os.replace(partial, path)


def _input_size(name: str, run: LoadedRun) -> int:
    if name == "policy":
        return int(run.actor_critic.obs_normalizer.mean.shape[0])
    return len(run.observation_index[name])
