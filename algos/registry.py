"""The algorithm registry: everything that makes demos, ppo and mappo differ, in one table.

All three are PPO on the shared reward with the centralized critic. An entry names the actor
it trains, how its agents' actions reach the motors, the actor's default sizes, and the extra
loss term and rollout metrics it brings. The trainer, the collector, the CLI and run loading
ask this registry and nothing else; a fourth algorithm is one more entry here (and its actor
in `actors.py` if none fits).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from mademos.algos.actors import Actor, CentralizedActor, DemosActor, LocalActors
from mademos.algos.demos import ConnectionMeter, decentralization_term
from mademos.algos.ppo import ExtraLoss
from mademos.errors import ConfigError


@dataclass(frozen=True)
class Algorithm:
    """One algorithm.

    Attributes:
        name: what `--algo` takes.
        summary: one line for `--help` and docs.
        actor_class: the actor; built as `actor_class(obs_index, branch_motor_index, obs_dim,
            num_motors, hidden, init_std)`.
        action_mode: the multi-agent env's action mode: `global` (every agent acts on all
            motors and the env sums them) or `local` (each agent acts on its branch's motors).
        actor_hidden: default hidden sizes of the actor (per branch for branch actors).
        local_inputs: each agent's outputs depend on its local observation only, so the
            branch policies can run apart (one per agent).
        extra_loss: added to PPO's loss, or None.
        measures_connections: the collector measures DEMOS's connection strengths C [b, b]
            and S [b, n] during rollouts (the actor has `branch_motors`), and the trainer
            draws them.
        per_agent_ratio: PPO's ratio is per agent (`PPOConfig.ratio` "auto" takes this).
    """

    name: str
    summary: str
    actor_class: type[Actor]
    action_mode: str
    actor_hidden: tuple[int, ...]
    local_inputs: bool
    extra_loss: ExtraLoss | None = None
    measures_connections: bool = False
    per_agent_ratio: bool = False

    def uses_per_agent_ratio(self, ratio: str) -> bool:
        """Whether PPO's `ratio` setting (auto, joint, per_agent) means per-agent ratios."""
        return self.per_agent_ratio if ratio == "auto" else ratio == "per_agent"

    def make_actor(
        self,
        obs_index: Mapping[str, Sequence[int]],
        branch_motor_index: Mapping[str, Sequence[int]],
        obs_dim: int,
        num_motors: int,
        hidden: Sequence[int],
        init_std: float,
    ) -> Actor:
        """The actor for agents with these local observation and motor indices."""
        return self.actor_class(
            obs_index, branch_motor_index, obs_dim, num_motors, hidden, init_std
        )

    def connection_meter(self, actor: Actor, p: float) -> ConnectionMeter | None:
        """The rollout meter of the connection strengths (L-p norms), or None."""
        return ConnectionMeter(actor.branch_motors, p) if self.measures_connections else None


DECENTRALIZATION = ExtraLoss(
    "decentralization",
    weight=lambda config: config.demos_lambda,
    mean_and_term=decentralization_term,
)

ALGORITHMS: dict[str, Algorithm] = {
    algorithm.name: algorithm
    for algorithm in (
        Algorithm(
            "demos",
            "DEMOS: per-branch policies over all motors, summed, with lambda * J_de",
            DemosActor,
            action_mode="global",
            actor_hidden=(256, 128, 64),
            local_inputs=True,
            extra_loss=DECENTRALIZATION,
            measures_connections=True,
        ),
        Algorithm(
            "ppo",
            "centralized PPO: one MLP from the global observation to every motor",
            CentralizedActor,
            action_mode="global",
            actor_hidden=(512, 256, 128),
            local_inputs=False,
        ),
        Algorithm(
            "mappo",
            "MAPPO: per-branch policies over their own motors, the centralized critic",
            LocalActors,
            action_mode="local",
            actor_hidden=(256, 128, 64),
            local_inputs=True,
            per_agent_ratio=True,
        ),
    )
}


def algorithm(name: str) -> Algorithm:
    """The registered algorithm `name`; ConfigError naming the choices otherwise."""
    if name not in ALGORITHMS:
        raise ConfigError(f"unknown algorithm '{name}'; choose one of {', '.join(ALGORITHMS)}")
    return ALGORITHMS[name]
