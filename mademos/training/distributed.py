"""Data-parallel training over processes with `torch.distributed` (gloo on CPU, nccl on GPU).

`torchrun --nproc_per_node=K -m mademos train ...` starts K trainers. Each simulates its own
robots with its own seed offset and collects its own rollout; they average gradients before
every optimizer step and the KL that adapts the learning rate, and fold every rank's
observations into one set of normalizer statistics after each rollout, so networks,
normalizers, learning rate and DEMOS masks stay identical. Rank 0 alone writes the run.

`Group.from_environment()` outside torchrun is a group of one, whose every operation is the
identity: a single process trains exactly as it always has.
"""

from __future__ import annotations

import os
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Any

import torch
import torch.distributed as dist

from mademos.algos.normalizer import RunningNormalizer

SUMMED = ("steps_per_s",)  # metrics that add over ranks; the others are averaged


@dataclass
class Group:
    """The trainer processes of one run.

    Attributes:
        rank: this process's rank (0 writes the run).
        world_size: the number of processes K.
        local_world_size: processes on this machine (they share its cores).
    """

    rank: int = 0
    world_size: int = 1
    local_world_size: int = 1

    @classmethod
    def from_environment(cls, device: str = "cpu") -> Group:
        """The group torchrun describes in the environment (WORLD_SIZE, RANK, ...), joined;
        a group of one without torchrun."""
        world_size = int(os.environ.get("WORLD_SIZE", "1"))
        if world_size == 1:
            return cls()
        if not dist.is_initialized():
            dist.init_process_group("nccl" if device == "cuda" else "gloo")
        return cls(
            rank=dist.get_rank(),
            world_size=world_size,
            local_world_size=int(os.environ.get("LOCAL_WORLD_SIZE", str(world_size))),
        )

    @property
    def is_main(self) -> bool:
        return self.rank == 0

    @property
    def parallel(self) -> bool:
        return self.world_size > 1

    def threads(self) -> int:
        """This process's share of the machine's cores."""
        return max(1, (os.cpu_count() or 1) // self.local_world_size)

    def broadcast_object(self, value: Any) -> Any:
        """Rank 0's `value` on every rank."""
        if not self.parallel:
            return value
        box = [value]
        dist.broadcast_object_list(box, src=0)
        return box[0]

    def broadcast_module(self, module: torch.nn.Module) -> None:
        """Rank 0's parameters and buffers on every rank."""
        if not self.parallel:
            return
        for tensor in [*module.parameters(), *module.buffers()]:
            dist.broadcast(tensor.data, src=0)

    def average_gradients(self, parameters: Iterable[torch.nn.Parameter]) -> None:
        """Every parameter's gradient averaged over the ranks (in place), in one reduction."""
        if not self.parallel:
            return
        grads = [p.grad for p in parameters if p.grad is not None]
        flat = torch.cat([g.reshape(-1) for g in grads])
        dist.all_reduce(flat)
        flat /= self.world_size
        offset = 0
        for grad in grads:
            grad.copy_(flat[offset : offset + grad.numel()].view_as(grad))
            offset += grad.numel()

    def mean(self, value: torch.Tensor) -> torch.Tensor:
        """The mean of a tensor over the ranks (a new tensor)."""
        if not self.parallel:
            return value
        total = value.detach().clone()
        dist.all_reduce(total)
        return total / self.world_size

    def any(self, flag: bool) -> bool:
        """Whether any rank's `flag` is true (a stop asked of one process stops all)."""
        if not self.parallel:
            return flag
        value = torch.tensor([float(flag)])
        dist.all_reduce(value, op=dist.ReduceOp.MAX)
        return bool(value.item())

    def reduce_row(self, row: Mapping[str, float]) -> dict[str, float]:
        """A metrics row over all ranks: rates summed, everything else averaged (NaN where
        no rank has a value, e.g. an iteration in which no episode ended)."""
        if not self.parallel:
            return dict(row)
        keys = list(row)
        values = torch.tensor([row[k] for k in keys], dtype=torch.float64)
        present = (~values.isnan()).to(torch.float64)
        both = torch.stack([values.nan_to_num(0.0), present])
        dist.all_reduce(both)
        total, counts = both
        reduced = {}
        for key, value, count in zip(keys, total.tolist(), counts.tolist(), strict=True):
            if key in SUMMED:
                reduced[key] = value
            else:
                reduced[key] = value / count if count else float("nan")
        return reduced

    def gather(self, value: Any) -> list[Any] | None:
        """Every rank's `value`, in rank order, on rank 0 (None elsewhere)."""
        if not self.parallel:
            return [value]
        values = [None] * self.world_size if self.is_main else None
        dist.gather_object(value, values, dst=0)
        return values

    def fold_normalizer(self, normalizer: RunningNormalizer, start: Mapping[str, torch.Tensor]):
        """Makes every rank's normalizer the fold of all ranks' observations since `start`
        (its state dict at the rollout's start), each rank having folded only its own."""
        if not self.parallel:
            return
        count0 = start["count"].double()
        mean0, var0 = start["mean"].double(), start["var"].double()
        count = normalizer.count.double()
        seen = count - count0
        # this rank's own data: its mean and sum of squared deviations, from the parallel
        # variance formula run backwards
        mean = (count * normalizer.mean.double() - count0 * mean0) / seen
        squares = (
            count * normalizer.var.double()
            - count0 * var0
            - count0 * seen / count * (mean - mean0) ** 2
        )
        moments = torch.cat([seen, seen * mean, squares + seen * mean**2])
        dist.all_reduce(moments)
        size = mean0.shape[0]
        total = moments[:1]
        data_mean = moments[1 : 1 + size] / total
        data_var = moments[1 + size :] / total - data_mean**2
        new_count = count0 + total
        delta = data_mean - mean0
        new_mean = mean0 + delta * total / new_count
        new_var = (
            count0 * var0 + total * data_var + delta**2 * count0 * total / new_count
        ) / new_count
        keep = normalizer.frozen
        normalizer.mean.copy_(torch.where(keep, start["mean"], new_mean.to(normalizer.mean.dtype)))
        normalizer.var.copy_(torch.where(keep, start["var"], new_var.to(normalizer.var.dtype)))
        normalizer.count.copy_(new_count)

    def close(self) -> None:
        if self.parallel and dist.is_initialized():
            dist.destroy_process_group()
