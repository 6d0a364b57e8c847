"""Precision choice, thread counts and the compile wrapper that falls back to eager PyTorch."""

from __future__ import annotations

import pytest
import torch

from mademos.algos import torch_runtime
from mademos.algos.torch_runtime import (
    Compiled,
    cpu_has_native_bfloat16,
    torch_threads,
    use_bfloat16,
)

CPU = torch.device("cpu")


@pytest.mark.parametrize(
    ("flags", "native"),
    [
        ("fpu avx512f amx_bf16 amx_tile", True),
        ("avx512f avx512_bf16", True),
        ("sse4_2 avx2", False),
    ],
)
def test_native_bfloat16_is_read_from_the_cpu_flags(flags, native, tmp_path):
    cpuinfo = tmp_path / "cpuinfo"
    cpuinfo.write_text(f"processor : 0\nflags : {flags}\n")
    assert cpu_has_native_bfloat16(cpuinfo) is native


def test_unreadable_cpuinfo_means_no_native_bfloat16(tmp_path):
    assert cpu_has_native_bfloat16(tmp_path / "missing") is False


@pytest.mark.parametrize("native", [True, False])
def test_auto_precision_follows_the_hardware(native, monkeypatch):
    monkeypatch.setattr(torch_runtime, "cpu_has_native_bfloat16", lambda: native)
    assert use_bfloat16("auto", CPU) is native
    assert use_bfloat16("bfloat16", CPU) is True
    assert use_bfloat16("float32", CPU) is False


def test_unknown_precision_is_refused():
    with pytest.raises(ValueError, match="precision must be one of"):
        use_bfloat16("float16", CPU)


def test_disabled_compile_calls_the_function_itself():
    calls = []
    wrapped = Compiled(lambda x: calls.append(x) or x + 1, enabled=False)
    assert wrapped(1) == 2 and calls == [1] and not wrapped.compiled


@pytest.mark.compile
def test_compiled_function_matches_eager():
    def f(x):
        return torch.exp(x).sum(dim=-1)

    x = torch.randn(8, 4)
    wrapped = Compiled(f)
    torch.testing.assert_close(wrapped(x), f(x))
    assert wrapped.compiled


def test_failed_compile_warns_once_and_runs_eagerly(monkeypatch):
    def broken_compile(fn, **kwargs):
        def fail(*args):
            raise RuntimeError("InvalidCxxCompiler: no working C++ compiler found")

        return fail

    monkeypatch.setattr(torch, "compile", broken_compile)
    wrapped = Compiled(lambda x: x * 2)
    with pytest.warns(RuntimeWarning, match="torch.compile failed.*InvalidCxxCompiler"):
        assert wrapped(3) == 6
    assert not wrapped.compiled
    assert wrapped(4) == 8  # eager from now on, no second warning


def test_errors_of_the_function_itself_still_raise():
    def bad(x):
        return x @ torch.ones(5)  # wrong shape: fails compiled, and again eagerly

    with (
        pytest.warns(RuntimeWarning),
        pytest.raises(RuntimeError, match="inconsistent tensor size"),
    ):
        Compiled(bad)(torch.ones(3))


def test_torch_threads_sets_the_count_inside_and_restores_it_after_errors():
    before = torch.get_num_threads()
    with pytest.raises(RuntimeError), torch_threads(1):
        assert torch.get_num_threads() == 1
        raise RuntimeError("stopped")
    assert torch.get_num_threads() == before
    with torch_threads(0):  # 0 leaves the count alone
        assert torch.get_num_threads() == before
