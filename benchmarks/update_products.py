"""The PPO update's matrix products alone, at the main job's shapes: one
minibatch of 3,072 samples forward and backward through the critic ([66] -> [512, 256, 128]
-> 1) and the four DEMOS branch actors ([20] -> [256, 128, 64] -> 16 each, one batched
product per layer), and a plain [3072, 512] x [512, 512] product for the CPU's reference
rate, on one thread and on two.

    python benchmarks/update_products.py

GFLOP/s count backward as twice the forward. Keep the machine otherwise idle.
"""

from __future__ import annotations

import itertools
import time
from collections.abc import Callable

import torch

BATCH, STATE, OBS, BRANCHES, MOTORS = 3072, 66, 20, 4, 16
CRITIC, ACTOR = (512, 256, 128), (256, 128, 64)


def seconds_per_call(call: Callable[[], object], repeats: int = 20) -> float:
    for _ in range(3):
        call()
    start = time.perf_counter()
    for _ in range(repeats):
        call()
    return (time.perf_counter() - start) / repeats


def critic_pass() -> tuple[Callable[[], None], int]:
    sizes = (STATE, *CRITIC, 1)
    layers: list[torch.nn.Module] = []
    for n_in, n_out in itertools.pairwise(sizes):
        layers += [torch.nn.Linear(n_in, n_out), torch.nn.ELU()]
    critic = torch.nn.Sequential(*layers[:-1])
    x = torch.randn(BATCH, STATE)
    macs = sum(a * b for a, b in itertools.pairwise(sizes))
    return lambda: critic(x).sum().backward(), macs


def actor_pass() -> tuple[Callable[[], None], int]:
    sizes = (OBS, *ACTOR, MOTORS)
    weights = [
        torch.randn(BRANCHES, a, b, requires_grad=True) for a, b in itertools.pairwise(sizes)
    ]
    x = torch.randn(BRANCHES, BATCH, OBS)

    def run() -> None:
        h = x
        for w in weights[:-1]:
            h = torch.nn.functional.elu(torch.bmm(h, w))
        torch.bmm(h, weights[-1]).sum().backward()

    macs = BRANCHES * sum(a * b for a, b in itertools.pairwise(sizes))
    return run, macs


def main() -> None:
    a, b = torch.randn(BATCH, 512), torch.randn(512, 512)
    print("| threads | critic fwd+bwd | actors fwd+bwd | plain product |\n|---|---|---|---|")
    for threads in (1, 2):
        torch.set_num_threads(threads)
        cells = []
        for make in (critic_pass, actor_pass):
            call, macs = make()
            t = seconds_per_call(call)
            cells.append(f"{1e3 * t:.1f} ms ({3 * 2 * macs * BATCH / t / 1e9:.0f} GFLOP/s)")
        t = seconds_per_call(lambda: a @ b, 30)
        cells.append(f"{2 * BATCH * 512 * 512 / t / 1e9:.0f} GFLOP/s")
        print(f"| {threads} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
