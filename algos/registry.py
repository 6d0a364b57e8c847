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
from mademos.algos.demos import ConnectionMeter, DemosConfig
from mademos.algos.names import SUMMARIES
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
        settings: the algorithm's own config class (DemosConfig), kept under the algorithm's
            name in the training config (`demos.*`); None: it has none, and such settings
            are refused. Its `extra_loss()` is added to PPO's loss.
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
    settings: type[DemosConfig] | None = None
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

    def extra_loss(self, settings: DemosConfig | None) -> ExtraLoss | None:
        """The term the algorithm adds to PPO's loss with its `settings`, or None."""
        return None if settings is None else settings.extra_loss()

    def connection_meter(
        self, actor: Actor, settings: DemosConfig | None
    ) -> ConnectionMeter | None:
        """The rollout meter of the connection strengths (L-p norms, the settings' p), or None."""
        if not self.measures_connections or settings is None:
            return None
        return ConnectionMeter(actor.branch_motors, settings.p)


ALGORITHMS: dict[str, Algorithm] = {
    algorithm.name: algorithm
    for algorithm in (
        Algorithm(
            "demos",
            SUMMARIES["demos"],
            DemosActor,
            action_mode="global",
            actor_hidden=(256, 128, 64),
            local_inputs=True,
            settings=DemosConfig,
            measures_connections=True,
        ),
        Algorithm(
            "ppo",
            SUMMARIES["ppo"],
            CentralizedActor,
            action_mode="global",
            actor_hidden=(512, 256, 128),
            local_inputs=False,
        ),
        Algorithm(
            "mappo",
            SUMMARIES["mappo"],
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
