"""`mademos decouple`: measure a DEMOS run's connection strengths on fresh deterministic
rollouts of its final policy, cut connections, and write the decoupled policy into the run
(`checkpoints/decoupled.pt`, `decoupling.json`, `plots/decoupling.png`).

Which connections go, by one of three rules:

- `strength` (the paper's): every i -> j with C_ij / C_jj < eta.
- `ablation`: every i -> j whose removal alone costs less than `max_loss` of the return, each
  connection's cost measured by a deterministic evaluation with only it cut, paired robot by
  robot with the uncut policy's (same seed, same starts).
- `joint`: the connections weakest first by C_ij / C_jj, each cut on top of the cuts kept so
  far and kept only while the policy with all of them loses less than `max_loss` of the
  return (paired as above). Single cuts cannot see connections that are dispensable alone
  and needed together; this sees the set it returns.
- by hand: `cut` the listed connections, or `keep` only the listed ones between branches.

Shapes: N robots, b branches, n motors.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import torch

from mademos.algos.decoupling import (
    Decoupling,
    connections,
    cut_connections,
    decouple,
    decoupling_by_cutting,
    subset_names,
)
from mademos.algos.demos import ConnectionMeter, relative_strength
from mademos.algos.registry import algorithm
from mademos.algos.torch_runtime import torch_threads
from mademos.defaults import EVAL_ROBOTS, EVAL_SEED
from mademos.errors import MademosError
from mademos.loaded_run import POLICY_THREADS, LoadedRun, load_run
from mademos.training import checkpoint as checkpoints
from mademos.training.atomic import atomic_open
from mademos.training.plots import decoupling_heatmap
from mademos.training.run_dir import DECOUPLED, RunDir
from mademos.workflows import progress
from mademos.workflows.evaluation import ci95, evaluate

CRITERIA = ("strength", "ablation", "joint")
EVALUATED = ("ablation", "joint")  # the criteria that evaluate the policy with cuts


@dataclass
class Measurement:
    """C [b, b] and S [b, n] of a policy over its deterministic rollouts, and the n motors'
    names."""

    strength: torch.Tensor
    motor: torch.Tensor
    motors: list[str]


def measure_connections(
    run: LoadedRun,
    num_envs: int = EVAL_ROBOTS,
    steps: int | None = None,
    seed: int = EVAL_SEED,
    p: float | None = None,
) -> Measurement:
    """Runs the run's deterministic policy (its mask applied) on `num_envs` robots of its own
    env for `steps` control steps (default: one episode) and measures C and S over every
    step, as in training but without exploration noise; C with L-`p` norms (default: the
    run's `demos.p`)."""
    actor, normalizer = run.actor_critic.actor, run.actor_critic.obs_normalizer
    meter = ConnectionMeter(actor.branch_motors, run.config.demos.p if p is None else p)
    env = run.make_env(num_envs)  # the multi-agent view: each agent acts on every motor
    motors = list(env.robot.motors)
    steps = steps or env.env.max_episode_steps
    try:
        obs, _ = env.reset(seed=seed)
        with progress.labelled("measuring the connections"), progress.bar(steps) as bar:
            for _ in range(steps):
                with torch.no_grad(), torch_threads(POLICY_THREADS):
                    outputs = actor.branch_outputs(normalizer(torch.as_tensor(env.merge(obs))))
                    meter.add(*meter.measure(outputs))
                actions = {a: outputs[:, i].double().numpy() for i, a in enumerate(env.agents)}
                obs, *_ = env.step(actions)
                bar.update()
    finally:
        env.close()
    return Measurement(meter.strength(), meter.motor(), motors)


def parse_connections(text: str, agents: list[str], where: str) -> list[tuple[int, int]]:
    """`A->B,C->D` as branch index pairs; a clear error (naming `where`) for a malformed item,
    an unknown branch or a branch's connection to itself."""
    pairs = []
    for item in text.split(","):
        source, arrow, target = item.strip().partition("->")
        if not arrow or not source or not target:
            raise MademosError(f"{where}: '{item}' is not a connection FROM->TO")
        for name in (source, target):
            if name not in agents:
                raise MademosError(
                    f"{where}: unknown branch '{name}' in '{item}'; branches: {', '.join(agents)}"
                )
        if source == target:
            raise MademosError(f"{where}: '{item}' is a branch's own outputs, which stay")
        pairs.append((agents.index(source), agents.index(target)))
    return pairs


class PairedReturns:
    """Per robot-episode returns of deterministic evaluations of one run under changing
    masks, against the run's policy as it was (the same seed and starts, so robot by robot)."""

    def __init__(self, run: LoadedRun, num_envs: int, steps: int | None, seed: int, episodes: int):
        self.run = run
        self.settings = {"seed": seed, "episodes": episodes, "steps": steps, "per_robot": True}
        self.num_envs = num_envs
        with progress.labelled("the policy as it is"):
            self.whole = self.returns()

    def returns(self) -> np.ndarray:
        """[num_envs * episodes] returns of the run's policy under its current mask."""
        measured = evaluate(self.run, self.num_envs, **self.settings)
        return np.asarray(measured["episode_returns"])

    def loss(self, label: str) -> dict[str, float]:
        """The return lost under the current mask: its mean, 95% half-width and fraction of
        the uncut return."""
        with progress.labelled(label):
            lost = self.whole - self.returns()
        return {
            "return_lost": float(lost.mean()),
            "return_lost_ci95": ci95(lost),
            "fraction_lost": float(lost.mean() / max(abs(self.whole.mean()), 1e-9)),
        }


def connection_costs(
    run: LoadedRun,
    num_envs: int = EVAL_ROBOTS,
    steps: int | None = None,
    seed: int = EVAL_SEED,
    episodes: int = 1,
) -> list[dict[str, Any]]:
    """What each connection contributes: for every connection i -> j the run's mask still
    keeps, the return of a deterministic evaluation (`episodes` episodes of `num_envs` robots)
    with only that connection cut, and the return lost against the uncut policy's evaluation
    (robot-episode by robot-episode on the same starts) with its 95% half-width. Restores the
    run's mask."""
    actor = run.actor_critic.actor
    kept_mask = actor.mask.clone()
    agents = list(actor.agents)
    paired = PairedReturns(run, num_envs, steps, seed, episodes)
    costs = []
    try:
        kept = connections(actor.branch_motors, kept_mask)
        for n, (i, j) in enumerate(kept, 1):
            actor.mask.copy_(cut_connections(actor.branch_motors, [(i, j)], kept_mask))
            label = f"cutting {agents[i]}->{agents[j]} ({n}/{len(kept)})"
            costs.append({"from": agents[i], "to": agents[j], **paired.loss(label)})
    finally:
        actor.mask.copy_(kept_mask)
    return costs


def joint_cuts(
    run: LoadedRun,
    relative: torch.Tensor,
    max_loss: float,
    num_envs: int = EVAL_ROBOTS,
    steps: int | None = None,
    seed: int = EVAL_SEED,
    episodes: int = 1,
) -> list[dict[str, Any]]:
    """The `joint` criterion's trials: the connections the run's mask keeps, weakest first by
    `relative` [b, b] (C_ij / C_jj), each cut on top of the cuts kept so far; an entry per
    trial with the return lost by the whole set tried (paired robot by robot with the uncut
    policy) and whether the cut stays (`cut`: the set loses less than `max_loss` of the
    return). Restores the run's mask."""
    actor = run.actor_critic.actor
    kept_mask = actor.mask.clone()
    agents = list(actor.agents)
    paired = PairedReturns(run, num_envs, steps, seed, episodes)
    candidates = sorted(
        connections(actor.branch_motors, kept_mask), key=lambda pair: float(relative[pair])
    )
    trials, cut = [], []
    try:
        for n, (i, j) in enumerate(candidates, 1):
            actor.mask.copy_(cut_connections(actor.branch_motors, [*cut, (i, j)], kept_mask))
            label = f"cutting {agents[i]}->{agents[j]} with {len(cut)} more ({n}/{len(candidates)})"
            trial = {"from": agents[i], "to": agents[j], "with_cut": len(cut), **paired.loss(label)}
            trial["cut"] = trial["fraction_lost"] < max_loss
            if trial["cut"]:
                cut.append((i, j))
            trials.append(trial)
    finally:
        actor.mask.copy_(kept_mask)
    return trials


def decouple_run(
    run_dir: str | Path,
    eta: float | None = None,
    eta_motor: float | None = None,
    num_envs: int = EVAL_ROBOTS,
    steps: int | None = None,
    seed: int = EVAL_SEED,
    criterion: str = "strength",
    max_loss: float = 0.01,
    cut: str | None = None,
    keep: str | None = None,
    p: float | None = None,
    episodes: int = 1,
) -> dict[str, Any]:
    """Decouples the run's last checkpoint and writes the result into the run; returns the
    record (also saved as decoupling.json and inside the decoupled checkpoint).

    Args:
        eta: the branch-level threshold on C_ij / C_jj (default: the run's
            `demos.threshold`, the paper's 0.04).
        eta_motor: the motor-level threshold on S_im / S_m for motors on several branches
            (None: no motor-level rule).
        steps: control steps of each measuring rollout and evaluation (default: one episode).
        criterion: `strength` (the paper's eta rule), `ablation` (cut what costs less than
            `max_loss` of the return, each connection measured alone) or `joint` (weakest
            first, each cut kept while all the cuts together cost less than `max_loss`).
        max_loss: the largest fraction of the return a cut (ablation) or the set of cuts
            (joint) may cost.
        cut: `A->B,...`: cut exactly these connections instead of a criterion.
        keep: `A->B,...`: keep only these connections between branches, cut all others.
        p: measure C with L-p norms (default: the run's `demos.p`), e.g. to compare runs
            trained with different p on one scale.
        episodes: episodes of every ablation or joint evaluation (more resolve smaller costs).
    """
    files = RunDir(run_dir)
    rule = _rule(criterion, cut, keep, eta, eta_motor, max_loss)
    run = load_run(run_dir)
    eta = _checked_thresholds(files, run, eta, eta_motor, p)
    actor = run.actor_critic.actor
    agents = list(actor.agents)
    # a mask by hand is checked before anything is measured: a typo fails at once
    by_hand = None
    if rule in ("cut", "keep"):
        by_hand = _by_hand(actor.branch_motors, actor.mask, agents, cut, keep)
    measured = measure_connections(run, num_envs, steps, seed, p)
    relative = relative_strength(measured.strength)
    costs = None
    if by_hand is not None:
        result = by_hand
    elif rule in EVALUATED:
        if rule == "ablation":
            costs = connection_costs(run, num_envs, steps, seed, episodes)
        else:
            costs = joint_cuts(run, relative, max_loss, num_envs, steps, seed, episodes)
        result = _cheap_cut(actor.branch_motors, actor.mask, agents, costs, max_loss)
    else:
        result = _by_strength(files, relative, actor, eta, measured.motor, eta_motor)
    evaluated = rule in EVALUATED
    record = {
        "rule": rule,
        "eta": eta if rule == "strength" else None,
        "eta_motor": eta_motor,
        "max_loss": max_loss if evaluated else None,
        "episodes": episodes if evaluated else None,
        "p": run.config.demos.p if p is None else p,
        "num_envs": num_envs,
        "steps": steps,
        "seed": seed,
        **run.checkpoint,
        **_strengths(measured, relative, actor.branch_motors, agents),
        "connection_costs": costs,
        **_outcome(result, agents, measured.motors),
    }
    _write(files, record, result.mask, actor.branch_motors, eta)
    return record


def _checked_thresholds(
    files: RunDir, run: LoadedRun, eta: float | None, eta_motor: float | None, p: float | None
) -> float:
    """eta (the run's `demos.threshold` where not given) after checking that the run has
    connections to cut and that the thresholds and p make sense."""
    if not algorithm(run.config.algo).measures_connections:
        raise MademosError(
            f"decouple {files.path}: a {run.config.algo} run has no connections between "
            "branches to cut; decoupling needs a demos run"
        )
    eta = run.config.demos.threshold if eta is None else eta
    if eta < 0 or (eta_motor is not None and eta_motor < 0):
        raise MademosError(f"decouple: thresholds must be >= 0, got eta {eta}, motor {eta_motor}")
    if p is not None and p < 1:
        raise MademosError(f"decouple: p must be >= 1, got {p}")
    return eta


def _by_strength(
    files: RunDir,
    relative: torch.Tensor,
    actor: Any,
    eta: float,
    motor: torch.Tensor,
    eta_motor: float | None,
) -> Decoupling:
    """The paper's rule: cut every i -> j with C_ij / C_jj [b, b] under eta (and, with
    `eta_motor`, every shared motor's output with S_im / S_m [b, n] under it)."""
    try:
        return decouple(relative, actor.branch_motors, eta, motor, eta_motor, mask=actor.mask)
    except ValueError as err:
        raise MademosError(f"decouple {files.path}: {err}") from err


def _cheap_cut(
    membership: torch.Tensor,
    mask: torch.Tensor,
    agents: list[str],
    costs: list[dict[str, Any]],
    max_loss: float,
) -> Decoupling:
    """The decoupling that cuts every connection whose `connection_costs` entry costs less
    than `max_loss` of the return (for `joint_cuts`' trials: the cuts it kept)."""
    cheap = [
        (agents.index(c["from"]), agents.index(c["to"]))
        for c in costs
        if c["fraction_lost"] < max_loss
    ]
    return decoupling_by_cutting(membership, cheap, mask)


def _rule(
    criterion: str,
    cut: str | None,
    keep: str | None,
    eta: float | None,
    eta_motor: float | None,
    max_loss: float,
) -> str:
    """Which rule the arguments ask for (strength, ablation, cut or keep); a clear error for
    arguments that do not go together."""
    if criterion not in CRITERIA:
        raise MademosError(f"decouple: criterion must be one of {', '.join(CRITERIA)}")
    if (cut is not None) + (keep is not None) + (criterion != "strength") > 1:
        raise MademosError("decouple: give one of --cut, --keep or --criterion ablation/joint")
    if (cut is not None or keep is not None) and (eta is not None or eta_motor is not None):
        raise MademosError("decouple: --cut and --keep make the mask by hand; drop --eta")
    if not 0 <= max_loss < 1:
        raise MademosError(
            f"decouple: max_loss is a fraction of the return in [0, 1), got {max_loss}"
        )
    return "cut" if cut is not None else "keep" if keep is not None else criterion


def _strengths(
    measured: Measurement, relative: torch.Tensor, membership: torch.Tensor, agents: list[str]
) -> dict[str, Any]:
    """The record's measured strengths: C_ij / C_jj, C_ij and S_im of the shared motors."""
    shared = (membership.sum(dim=0) > 1).nonzero().flatten().tolist()
    return {
        "branches": agents,
        "relative_strength": relative.tolist(),
        "strength": measured.strength.tolist(),
        "motor_strength": {
            measured.motors[m]: {a: float(measured.motor[i, m]) for i, a in enumerate(agents)}
            for m in shared
        },
    }


def _outcome(result: Decoupling, agents: list[str], motors: list[str]) -> dict[str, Any]:
    """The record's removed connections and outputs, subsets and mask."""
    return {
        "removed": [[agents[i], agents[j]] for i, j in result.removed],
        "removed_motors": [[agents[i], motors[m]] for i, m in result.removed_motors],
        "subsets": subset_names(result.subsets, agents),
        "mask": result.mask.tolist(),
    }


def _write(
    files: RunDir,
    record: dict[str, Any],
    mask: torch.Tensor,
    membership: torch.Tensor,
    eta: float,
) -> None:
    """The decoupled checkpoint (the last one with the new mask and the record), the record
    as decoupling.json and the heatmap."""
    payload = checkpoints.load(files.checkpoint("last"))
    payload["policy"]["actor.mask"] = mask.clone()
    payload["decoupling"] = record
    checkpoints.save_atomic(payload, files.checkpoint(DECOUPLED))
    with atomic_open(files.decoupling_path) as handle:
        json.dump(record, handle, indent=2)
    decoupling_heatmap(
        np.asarray(record["relative_strength"]),
        mask.numpy(),
        membership.numpy(),
        record["branches"],
        eta,
        files.plot("decoupling.png"),
    )


def _by_hand(
    membership: torch.Tensor,
    mask: torch.Tensor,
    agents: list[str],
    cut: str | None,
    keep: str | None,
) -> Decoupling:
    """The decoupling that cuts the connections listed in `cut`, or all but those in `keep`."""
    if cut is not None:
        return decoupling_by_cutting(membership, parse_connections(cut, agents, "--cut"), mask)
    kept = set(parse_connections(keep, agents, "--keep")) if keep else set()
    removed = [pair for pair in connections(membership) if pair not in kept]
    return decoupling_by_cutting(membership, removed, mask)
