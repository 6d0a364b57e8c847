"""How the networks run fast: bfloat16 matrix products, torch.compile and CPU thread counts,
each picked for the hardware; the first two fall back to plain float32 eager PyTorch rather
than stopping a run."""

from __future__ import annotations

import contextlib
import functools
import warnings
from collections.abc import Callable
from pathlib import Path
from typing import Any

import torch

PRECISIONS = ("auto", "float32", "bfloat16")


def cpu_has_native_bfloat16(cpuinfo: Path = Path("/proc/cpuinfo")) -> bool:
    """True when the CPU multiplies bfloat16 matrices in hardware (AMX or AVX512-BF16); on
    other CPUs oneDNN emulates bfloat16 and it is slower than float32."""
    try:
        flags = cpuinfo.read_text()
    except OSError:
        return False
    return "amx_bf16" in flags or "avx512_bf16" in flags


def use_bfloat16(precision: str, device: torch.device) -> bool:
    """Whether `precision` ("auto", "float32" or "bfloat16") means bfloat16 on `device`;
    "auto" picks it where the hardware has it."""
    if precision not in PRECISIONS:
        raise ValueError(f"precision must be one of {PRECISIONS}, got '{precision}'")
    if precision != "auto":
        return precision == "bfloat16"
    if device.type == "cuda":
        return torch.cuda.is_bf16_supported()
    return device.type == "cpu" and cpu_has_native_bfloat16()


def network_precision(device: torch.device, bfloat16: bool) -> contextlib.AbstractContextManager:
    """Autocast context: linear layers in bfloat16 when asked, everything else float32."""
    return torch.autocast(device.type, dtype=torch.bfloat16, enabled=bfloat16)


@contextlib.contextmanager
def torch_threads(count: int):
    """Runs the block with `count` CPU threads for torch (0: leave the count as it is)."""
    previous = torch.get_num_threads()
    if count:
        torch.set_num_threads(count)
    try:
        yield
    finally:
        torch.set_num_threads(previous)


class Compiled:
    """`fn` compiled with torch.compile for fixed shapes, or `fn` itself when `enabled` is
    false. A compile that fails (no C++ compiler, an unsupported op) warns once and the call
    is run eagerly from then on, so a run never stops for an optimization.

    Attributes:
        compiled: whether calls still go through the compiled function.
    """

    def __init__(self, fn: Callable[..., Any], enabled: bool = True):
        self.fn = fn
        self.compiled = enabled
        self._compiled_fn = torch.compile(fn, dynamic=False) if enabled else None
        functools.update_wrapper(self, fn)

    def __call__(self, *args: Any, **kwargs: Any) -> Any:
        if not self.compiled:
            return self.fn(*args, **kwargs)
        try:
            return self._compiled_fn(*args, **kwargs)
        except Exception as err:  # any compiler failure; the eager call decides
            self.compiled = False
            warnings.warn(
                f"torch.compile failed for {getattr(self.fn, '__qualname__', self.fn)}; "
                f"running it eagerly ({type(err).__name__}: {str(err).splitlines()[0][:200]})",
                RuntimeWarning,
                stacklevel=2,
            )
            return self.fn(*args, **kwargs)
