"""The PPO core shared by ppo, mappo and demos: loss terms as pure functions and the update.

Shapes: B samples in a minibatch, n motors.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Protocol

import torch
from torch import nn

from mademos.algos.actors import Actor
from mademos.algos.critic import Critic
from mademos.algos.normalizer import RunningNormalizer
from mademos.algos.storage import RolloutStorage
from mademos.algos.torch_runtime import Compiled, network_precision

RATIOS = ("auto", "joint", "per_agent")


@dataclass
class PPOConfig:
    """PPO hyperparameters; defaults are the paper's table (and rsl_rl's where it is silent).

    Attributes:
        steps_per_env: rollout length per robot and iteration.
        epochs: passes over each rollout.
        minibatches: minibatches per pass.
        learning_rate: initial learning rate (adapted from the KL).
        weight_decay: AdamW weight decay.
        gamma, lam: discount and GAE lambda.
        clip: surrogate ratio and value clipping range.
        entropy_coef: entropy bonus weight.
        value_coef: value loss weight.
        desired_kl: target KL of the adaptive learning rate (0: fixed learning rate).
        max_grad_norm: gradient-norm clip.
        init_std: initial action standard deviation.
        ratio: the surrogate's probability ratio: `joint` (one over the robot's whole action),
            `per_agent` (one per agent over its own action, each clipped: MAPPO as Yu et al.
            define it) or `auto`, the algorithm's (per_agent for mappo, joint for ppo and
            demos, whose agents all act on every motor).
    """

    steps_per_env: int = 24
    epochs: int = 5
    minibatches: int = 4
    learning_rate: float = 5e-4
    weight_decay: float = 0.01
    gamma: float = 0.99
    lam: float = 0.95
    clip: float = 0.2
    entropy_coef: float = 0.005
    value_coef: float = 1.0
    desired_kl: float = 0.01
    max_grad_norm: float = 1.0
    init_std: float = 1.0
    ratio: str = "auto"

    def __post_init__(self):
        if self.learning_rate <= 0:
            raise ValueError(f"learning_rate must be positive, got {self.learning_rate}")
        if self.steps_per_env < 1 or self.epochs < 1 or self.minibatches < 1:
            raise ValueError("steps_per_env, epochs and minibatches must be at least 1")
        if not 0 < self.gamma <= 1 or not 0 <= self.lam <= 1:
            raise ValueError("gamma must be in (0, 1] and lam in [0, 1]")
        if self.clip <= 0 or self.max_grad_norm <= 0 or self.init_std <= 0:
            raise ValueError("clip, max_grad_norm and init_std must be positive")
        if self.ratio not in RATIOS:
            raise ValueError(f"ratio must be one of {', '.join(RATIOS)}, got '{self.ratio}'")


@dataclass(frozen=True)
class ExtraLoss:
    """A term an algorithm adds to PPO's loss as `weight * term`; a weight of 0 switches it
    off (the term is then neither computed nor logged). The algorithm's own config makes it
    (`DemosConfig.extra_loss`).

    Attributes:
        name: the term's name, logged as `loss/<name>`.
        weight: the term's weight.
        mean_and_term: (actor, normalized observations [B, D]) -> (action mean [B, n], the
            term as a scalar), both from one pass through the actor.
    """

    name: str
    weight: float
    mean_and_term: Callable[[Actor, torch.Tensor], tuple[torch.Tensor, torch.Tensor]]


def surrogate_loss(
    log_probs: torch.Tensor, old_log_probs: torch.Tensor, advantages: torch.Tensor, clip: float
) -> torch.Tensor:
    """Clipped surrogate [B] -> scalar: -mean(min(r A, clip(r, 1 +- clip) A))."""
    ratio = torch.exp(log_probs - old_log_probs)
    clipped = ratio.clamp(1.0 - clip, 1.0 + clip)
    return -torch.min(ratio * advantages, clipped * advantages).mean()


def per_agent_surrogate_loss(
    log_probs: torch.Tensor,
    old_log_probs: torch.Tensor,
    agent_motors: torch.Tensor,
    advantages: torch.Tensor,
    clip: float,
) -> torch.Tensor:
    """MAPPO's clipped surrogate (Yu et al.): one ratio per agent over its own motors,
    r_i = exp(sum_{m in M_i} log p(a_m) - log p_old(a_m)), each clipped;
    -mean over samples and agents of min(r_i A, clip(r_i, 1 +- clip) A).

    Args:
        log_probs, old_log_probs: [B, n] per-motor log densities of the taken actions.
        agent_motors: [g, n] 1 where motor m is in agent i's action.
        advantages: [B] (shared by the agents: one reward).
    """
    ratio = torch.exp((log_probs - old_log_probs) @ agent_motors.T)  # [B, g]
    clipped = ratio.clamp(1.0 - clip, 1.0 + clip)
    shared = advantages[:, None]
    return -torch.min(ratio * shared, clipped * shared).mean()


def value_loss(
    values: torch.Tensor, old_values: torch.Tensor, returns: torch.Tensor, clip: float
) -> torch.Tensor:
    """Clipped value loss [B] -> scalar: mean(max((v - R)^2, (v_clipped - R)^2))."""
    clipped = old_values + (values - old_values).clamp(-clip, clip)
    return torch.max((values - returns).square(), (clipped - returns).square()).mean()


def gaussian_kl(
    old_mean: torch.Tensor, old_std: torch.Tensor, mean: torch.Tensor, std: torch.Tensor
) -> torch.Tensor:
    """KL(old || new) of diagonal Gaussians [B, n] -> scalar batch mean."""
    kl = (
        torch.log(std / old_std)
        + (old_std.square() + (old_mean - mean).square()) / (2 * std.square())
        - 0.5
    )
    return kl.sum(dim=-1).mean()


def adapt_learning_rate(lr: float, kl: float, desired: float) -> float:
    """rsl_rl's schedule: shrink by 1.5 when the KL is over twice the target, grow by 1.5 when
    under half of it, within [1e-5, 1e-2]."""
    if kl > 2.0 * desired:
        return max(1e-5, lr / 1.5)
    if 0.0 < kl < desired / 2.0:
        return min(1e-2, lr * 1.5)
    return lr


class ActorCritic(nn.Module):
    """An actor, the centralized critic and their input normalizers.

    Args:
        actor: one of the three actors.
        critic: the value network on the privileged state.
        obs_dim, state_dim: sizes of the global observation and privileged state.
    """

    def __init__(self, actor: Actor, critic: Critic, obs_dim: int, state_dim: int):
        super().__init__()
        self.actor, self.critic = actor, critic
        self.obs_normalizer = RunningNormalizer(obs_dim)
        self.state_normalizer = RunningNormalizer(state_dim)

    def normalize(
        self, obs: torch.Tensor, state: torch.Tensor
    ) -> tuple[torch.Tensor, torch.Tensor]:
        return self.obs_normalizer(obs), self.state_normalizer(state)

    def update_normalizers(self, obs: torch.Tensor, state: torch.Tensor) -> None:
        self.obs_normalizer.update(obs)
        self.state_normalizer.update(state)


class ProcessSync(Protocol):
    """How data-parallel trainers agree (`training.distributed.Group`): the same gradients and
    the same KL on every process."""

    def average_gradients(self, parameters) -> None: ...

    def mean(self, value: torch.Tensor) -> torch.Tensor: ...


class PPO:
    """The update: clipped surrogate + value loss - entropy bonus (+ the algorithm's extra
    term: lambda J_de for DEMOS).

    Args:
        actor_critic: the actor-critic being trained, already on its device.
        config: hyperparameters.
        extra_loss: the algorithm's extra term (its registry entry's), or None.
        agent_motors: [g, n] each agent's motors, for per-agent ratios; None: one joint ratio.
        bfloat16: run the networks' matrix products in bfloat16 (parameters, losses and the
            optimizer stay float32).
        compiled: compute the losses (and their backward) with torch.compile.
        after_step: called after every optimizer step (frozen branches are written back).
        sync: with several trainer processes, averages their gradients and KLs; None: one.
    """

    def __init__(
        self,
        actor_critic: ActorCritic,
        config: PPOConfig,
        extra_loss: ExtraLoss | None = None,
        agent_motors: torch.Tensor | None = None,
        bfloat16: bool = False,
        compiled: bool = False,
        after_step: Callable[[], None] | None = None,
        sync: ProcessSync | None = None,
    ):
        self.actor_critic, self.config, self.bfloat16 = actor_critic, config, bfloat16
        self.after_step, self.sync = after_step, sync
        self.agent_motors = agent_motors
        self.extra_loss = extra_loss if extra_loss and extra_loss.weight > 0 else None
        self.device = next(actor_critic.parameters()).device
        self.learning_rate = config.learning_rate
        # the fused kernel: one pass over all parameters, cheaper than foreach (docs/BENCHMARKS.md)
        self.optimizer = torch.optim.AdamW(
            actor_critic.parameters(),
            lr=config.learning_rate,
            weight_decay=config.weight_decay,
            fused=True,
        )
        self.minibatch_losses = Compiled(self._minibatch_losses, compiled)

    def _minibatch_losses(self, batch: dict[str, torch.Tensor]) -> dict[str, torch.Tensor]:
        with network_precision(self.device, self.bfloat16):
            return self.losses(batch)

    def losses(self, batch: dict[str, torch.Tensor]) -> dict[str, torch.Tensor]:
        """Every loss term of one minibatch (normalized obs and states) as scalars."""
        c, actor, extra = self.config, self.actor_critic.actor, self.extra_loss
        if extra is not None:
            mean, extra_term = extra.mean_and_term(actor, batch["obs"])
        else:
            mean = actor(batch["obs"]).float()
        std = actor.log_std.exp().expand_as(mean)
        distribution = torch.distributions.Normal(mean, std)
        motor_log_probs = distribution.log_prob(batch["actions"])
        advantages = batch["advantages"]
        advantages = (advantages - advantages.mean()) / (advantages.std() + 1e-8)
        if self.agent_motors is None:
            log_probs = motor_log_probs.sum(dim=-1)
            surrogate = surrogate_loss(log_probs, batch["log_probs"], advantages, c.clip)
        else:
            old = torch.distributions.Normal(batch["means"], batch["stds"])
            surrogate = per_agent_surrogate_loss(
                motor_log_probs,
                old.log_prob(batch["actions"]),
                self.agent_motors,
                advantages,
                c.clip,
            )
        terms = {
            "surrogate": surrogate,
            "value": value_loss(
                self.actor_critic.critic(batch["states"]).float(),
                batch["values"],
                batch["returns"],
                c.clip,
            ),
            "entropy": distribution.entropy().sum(dim=-1).mean(),
        }
        with torch.no_grad():
            terms["kl"] = gaussian_kl(batch["means"], batch["stds"], mean, std)
        if extra is not None:
            terms[extra.name] = extra_term
        return terms

    def total_loss(self, terms: dict[str, torch.Tensor]) -> torch.Tensor:
        c = self.config
        loss = (
            terms["surrogate"] + c.value_coef * terms["value"] - c.entropy_coef * terms["entropy"]
        )
        if self.extra_loss is not None:
            loss = loss + self.extra_loss.weight * terms[self.extra_loss.name]
        return loss

    def update(self, storage: RolloutStorage, generator: torch.Generator) -> dict[str, float]:
        """Epochs of minibatch updates; returns each term's mean and the final learning rate."""
        c = self.config
        sums: dict[str, float] = {}
        count = 0
        for batch in storage.minibatches(c.minibatches, c.epochs, generator):
            terms = self.minibatch_losses(batch)
            if c.desired_kl > 0:
                kl = terms["kl"] if self.sync is None else self.sync.mean(terms["kl"])
                self.learning_rate = adapt_learning_rate(
                    self.learning_rate, float(kl), c.desired_kl
                )
                for group in self.optimizer.param_groups:
                    group["lr"] = self.learning_rate
            self.optimizer.zero_grad(set_to_none=True)
            self.total_loss(terms).backward()
            if self.sync is not None:
                self.sync.average_gradients(self.actor_critic.parameters())
            nn.utils.clip_grad_norm_(self.actor_critic.parameters(), c.max_grad_norm)
            self.optimizer.step()
            if self.after_step is not None:
                self.after_step()
            for name, value in terms.items():
                sums[name] = sums.get(name, 0.0) + float(value.detach())
            count += 1
        means = {f"loss/{name}": total / count for name, total in sums.items()}
        means["learning_rate"] = self.learning_rate
        means["action_std"] = float(self.actor_critic.actor.log_std.detach().exp().mean())
        return means
