"""PPO: loss terms on tiny tensors, the KL, the config's checks; the update's loss against a
hand computation on one minibatch (with and without the DEMOS term), the adaptive learning rate
inside the update loop, and rollout and update agreeing (ratio 1, KL 0) for every algorithm and
precision."""

from __future__ import annotations

import math

import pytest
import torch

from mademos.algos import ppo as ppo_module
from mademos.algos.actors import CentralizedActor, DemosActor
from mademos.algos.critic import Critic
from mademos.algos.demos import DemosConfig, decentralization_loss
from mademos.algos.ppo import (
    PPO,
    ActorCritic,
    PPOConfig,
    adapt_learning_rate,
    gaussian_kl,
    surrogate_loss,
    value_loss,
)
from mademos.algos.registry import algorithm
from mademos.algos.storage import RolloutStorage
from mademos.training import train_config
from mademos.training.trainer import Trainer


def test_surrogate_clips_the_ratio():
    old = torch.zeros(3)
    new = torch.log(torch.tensor([1.5, 0.5, 1.0]))  # ratios 1.5, 0.5, 1.0
    advantages = torch.tensor([1.0, -1.0, 2.0])
    # min(r A, clip(r) A): 1.5 -> clipped 1.2 * 1; 0.5 * -1 = -0.5 vs 0.8 * -1 = -0.8 -> -0.8; 2
    expected = -(1.2 - 0.8 + 2.0) / 3
    assert float(surrogate_loss(new, old, advantages, clip=0.2)) == pytest.approx(expected)


def test_value_loss_takes_the_larger_of_clipped_and_unclipped():
    values = torch.tensor([1.0, 0.0])
    old = torch.tensor([0.5, 0.0])
    returns = torch.tensor([2.0, 1.0])
    # sample 0: unclipped (1 - 2)^2 = 1; clipped 0.5 + 0.2 = 0.7 -> (0.7 - 2)^2 = 1.69
    # sample 1: both (0 - 1)^2 = 1
    assert float(value_loss(values, old, returns, clip=0.2)) == pytest.approx((1.69 + 1.0) / 2)


def test_value_loss_clips_a_downward_move_too():
    values = torch.tensor([0.0, 0.6])
    old = torch.tensor([0.5, 0.5])
    returns = torch.tensor([-1.0, 0.0])
    # sample 0: unclipped (0 + 1)^2 = 1; clipped 0.5 - 0.2 = 0.3 -> 1.3^2 = 1.69
    # sample 1: within the clip range: both (0.6 - 0)^2 = 0.36
    assert float(value_loss(values, old, returns, clip=0.2)) == pytest.approx((1.69 + 0.36) / 2)


def test_gaussian_kl_with_unequal_stds_is_the_batch_mean_of_the_motor_sums():
    old_mean = torch.tensor([[0.0, 0.0], [0.0, 1.0]])  # [B=2, n=2]
    old_std = torch.tensor([[2.0, 1.0], [2.0, 2.0]])
    mean = torch.tensor([[1.0, 0.0], [0.0, 1.0]])
    std = torch.tensor([[0.5, 1.0], [1.0, 2.0]])
    # KL = log(s / s_old) + (s_old^2 + (m_old - m)^2) / (2 s^2) - 1/2 per motor:
    # sample 0: log(1/4) + 5 / 0.5 - 0.5 = 9.5 - log 4 ; and 0
    # sample 1: log(1/2) + 4 / 2 - 0.5 = 1.5 - log 2 ; and 0
    expected = (9.5 - math.log(4.0) + 1.5 - math.log(2.0)) / 2
    assert float(gaussian_kl(old_mean, old_std, mean, std)) == pytest.approx(expected)


def test_gaussian_kl():
    mean, std = torch.zeros(1, 2), torch.ones(1, 2)
    assert float(gaussian_kl(mean, std, mean, std)) == 0.0
    shifted = torch.tensor([[1.0, 0.0]])
    assert float(gaussian_kl(mean, std, shifted, std)) == pytest.approx(0.5)
    wider = torch.full((1, 2), 2.0)
    expected = 2 * (math.log(2.0) + 1 / 8 - 0.5)
    assert float(gaussian_kl(mean, std, mean, wider)) == pytest.approx(expected)


@pytest.mark.parametrize(
    ("kl", "expected"),
    # just over twice the target shrinks, just under half of it grows
    [(0.05, 1e-3 / 1.5), (0.021, 1e-3 / 1.5), (0.001, 1.5e-3), (0.0049, 1.5e-3), (0.01, 1e-3)],
)
def test_adaptive_learning_rate(kl, expected):
    assert adapt_learning_rate(1e-3, kl, desired=0.01) == pytest.approx(expected)


def test_learning_rate_stays_in_bounds():
    assert adapt_learning_rate(1e-5, 1.0, 0.01) == 1e-5
    assert adapt_learning_rate(1.2e-5, 1.0, 0.01) == 1e-5
    assert adapt_learning_rate(1e-2, 0.0001, 0.01) == 1e-2
    assert adapt_learning_rate(9e-3, 0.0001, 0.01) == 1e-2


@pytest.mark.parametrize("kl", [0.02, 0.005, 0.0])
def test_learning_rate_holds_on_the_band_edges_and_at_zero_kl(kl):
    # strict inequalities: exactly twice or half the target keeps the rate; a KL of 0 (no
    # information, e.g. a frozen policy) does not grow it either
    assert adapt_learning_rate(1e-3, kl, desired=0.01) == 1e-3


def test_paper_defaults():
    config = PPOConfig()
    assert (config.steps_per_env, config.epochs, config.minibatches) == (24, 5, 4)
    assert (config.gamma, config.lam, config.clip) == (0.99, 0.95, 0.2)
    assert (config.entropy_coef, config.desired_kl, config.learning_rate) == (0.005, 0.01, 5e-4)
    assert config.weight_decay == 0.01
    demos = DemosConfig()
    assert (demos.weight, demos.p, demos.threshold, demos.decouple_at) == (0.01, 2.0, 0.04, 0)
    assert (config.value_coef, config.max_grad_norm, config.init_std) == (1.0, 1.0, 1.0)


def test_negative_learning_rate_is_refused():
    with pytest.raises(ValueError, match="learning_rate"):
        PPOConfig(learning_rate=-1e-3)


@pytest.mark.parametrize(
    "field",
    [
        {"learning_rate": 0.0},
        {"steps_per_env": 0},
        {"epochs": 0},
        {"minibatches": 0},
        {"gamma": 0.0},
        {"gamma": 1.01},
        {"lam": -0.1},
        {"lam": 1.01},
        {"clip": 0.0},
        {"max_grad_norm": 0.0},
        {"init_std": 0.0},
    ],
)
def test_each_out_of_range_field_alone_is_refused(field):
    with pytest.raises(ValueError):
        PPOConfig(**field)


@pytest.mark.parametrize(
    "field", [{"weight": -0.01}, {"p": 0.99}, {"threshold": -0.1}, {"decouple_at": -1}]
)
def test_each_out_of_range_demos_setting_alone_is_refused(field):
    with pytest.raises(ValueError, match="demos"):
        DemosConfig(**field)


def test_the_edges_of_the_valid_ranges_are_accepted():
    PPOConfig(steps_per_env=1, epochs=1, minibatches=1, gamma=1.0, lam=0.0)
    PPOConfig(lam=1.0, learning_rate=1e-9, clip=1e-9)
    DemosConfig(weight=0.0, p=1.0, threshold=0.0)


def test_actor_critic_normalizes_observations_and_states_separately():
    actor = CentralizedActor({"A": [0, 1, 2]}, {"A": [0, 1]}, 3, 2, hidden=(4,))
    policy = ActorCritic(actor, Critic(2, (4,)), obs_dim=3, state_dim=2)
    obs, states = torch.randn(50, 3) * 4 + 2, torch.randn(50, 2) - 7
    policy.update_normalizers(obs, states)
    obs_n, states_n = policy.normalize(obs, states)
    torch.testing.assert_close(obs_n, policy.obs_normalizer(obs))
    torch.testing.assert_close(states_n, policy.state_normalizer(states))
    assert float(policy.obs_normalizer.count) == 50 and float(policy.state_normalizer.count) == 50
    torch.testing.assert_close(obs_n.mean(dim=0), torch.zeros(3), atol=1e-2, rtol=0)


def tiny_update_setup(seed=0, actor=None, mean_shift=0.0):
    """A two-branch DEMOS policy (or `actor`) and a filled 4 x 8 rollout whose stored action
    means are shifted by `mean_shift` from random (a large shift forces a large KL)."""
    torch.manual_seed(seed)
    if actor is None:
        actor = DemosActor({"A": [0, 1, 2], "B": [3, 4]}, {"A": [0], "B": [1, 2]}, 5, 3, (16, 8))
    policy = ActorCritic(actor, Critic(4, (16, 8)), obs_dim=5, state_dim=4)
    storage = RolloutStorage(
        steps=4, num_envs=8, obs_dim=5, state_dim=4, num_motors=3, device="cpu"
    )
    for _ in range(4):
        mean = torch.randn(8, 3)
        storage.add(
            obs=torch.randn(8, 5),
            states=torch.randn(8, 4),
            actions=mean + torch.randn(8, 3),
            means=mean + mean_shift,
            stds=torch.ones(8, 3),
            log_probs=torch.randn(8),
            values=torch.randn(8),
            rewards=torch.randn(8),
            dones=torch.zeros(8),
        )
    storage.finish(torch.zeros(8), 0.99, 0.95)
    return policy, storage


@pytest.mark.compile
def test_compiled_update_matches_eager():
    results = []
    for compiled in (False, True):
        policy, storage = tiny_update_setup()
        ppo = PPO(
            policy,
            PPOConfig(epochs=2, minibatches=2),
            DemosConfig().extra_loss(),
            compiled=compiled,
        )
        losses = ppo.update(storage, torch.Generator().manual_seed(0))
        results.append((losses, [p.detach().clone() for p in policy.parameters()]))
        assert ppo.minibatch_losses.compiled is compiled
    (eager_losses, eager_params), (compiled_losses, compiled_params) = results
    assert set(eager_losses) == set(compiled_losses)
    for name, value in eager_losses.items():
        assert compiled_losses[name] == pytest.approx(value, rel=1e-4, abs=1e-6), name
    for a, b in zip(eager_params, compiled_params, strict=True):
        torch.testing.assert_close(a, b, rtol=1e-4, atol=1e-6)


# -- the loss inside the update ----------------------------------------------------------------

COEFS = {"value_coef": 0.7, "entropy_coef": 0.3, "clip": 0.25}


def first_minibatch(storage):
    return next(storage.minibatches(2, 1, torch.Generator().manual_seed(0)))


@torch.no_grad()
def hand_terms(policy, batch, clip, p):
    """Every loss term of `batch` written out from the formulas (paper, Methods; PPO)."""
    actor = policy.actor
    outputs = actor.branch_outputs(batch["obs"])  # [B, b, n]
    mean = outputs.sum(dim=1)
    log_std = actor.log_std
    std = log_std.exp()
    actions = batch["actions"]
    # log N(a; mu, sigma) summed over motors
    log_probs = (
        -0.5 * ((actions - mean) / std).square() - log_std - 0.5 * math.log(2 * math.pi)
    ).sum(dim=1)
    advantages = batch["advantages"]
    advantages = (advantages - advantages.mean()) / advantages.std()
    ratio = (log_probs - batch["log_probs"]).exp()
    surrogate = -torch.minimum(ratio * advantages, ratio.clamp(1 - clip, 1 + clip) * advantages)
    values = policy.critic(batch["states"])
    clipped = batch["values"] + (values - batch["values"]).clamp(-clip, clip)
    value = torch.maximum(
        (values - batch["returns"]).square(), (clipped - batch["returns"]).square()
    )
    # Gaussian entropy: sum over motors of 1/2 log(2 pi e sigma^2), the same for every sample
    entropy = (0.5 * math.log(2 * math.pi * math.e) + log_std).sum()
    off = outputs * (1 - actor.branch_motors)
    decentralization = off.abs().pow(p).sum(dim=2).pow(1 / p).sum(dim=1)
    return {
        "surrogate": float(surrogate.mean()),
        "value": float(value.mean()),
        "entropy": float(entropy),
        "decentralization": float(decentralization.mean()),
    }


def scaled_outputs(policy, factor=50.0):
    """Scales the DEMOS branches' last layer so off-branch outputs are of order 1 (their
    initialization is tiny), which makes J_de count in the total."""
    with torch.no_grad():
        policy.actor.branches.nets.weights[-1].mul_(factor)


def test_total_loss_combines_the_terms_with_their_signs_and_weights():
    policy, _ = tiny_update_setup()
    config = PPOConfig(**COEFS)
    terms = {"surrogate": 1.5, "value": 2.0, "entropy": 3.0, "kl": 9.0}
    rl = 1.5 + 0.7 * 2.0 - 0.3 * 3.0  # the KL is logged, never optimized
    terms = {name: torch.tensor(value) for name, value in terms.items()}
    assert float(PPO(policy, config).total_loss(terms)) == pytest.approx(rl)
    terms["decentralization"] = torch.tensor(5.0)
    demos = PPO(policy, config, DemosConfig(weight=0.4).extra_loss())
    assert float(demos.total_loss(terms)) == pytest.approx(rl + 0.4 * 5.0)


@pytest.mark.parametrize("p", [2.0, 3.0])
def test_demos_losses_match_a_hand_computation_on_one_minibatch(p):
    policy, storage = tiny_update_setup()
    scaled_outputs(policy)
    ppo = PPO(policy, PPOConfig(**COEFS), DemosConfig(weight=0.4, p=p).extra_loss())
    batch = first_minibatch(storage)
    terms = ppo.minibatch_losses(batch)
    expected = hand_terms(policy, batch, clip=0.25, p=p)
    assert set(terms) == {"surrogate", "value", "entropy", "kl", "decentralization"}
    for name, value in expected.items():
        assert float(terms[name].detach()) == pytest.approx(value, rel=1e-4, abs=1e-6), name
    assert expected["decentralization"] > 0.1  # large enough to be seen in the total
    total = (
        expected["surrogate"]
        + 0.7 * expected["value"]
        - 0.3 * expected["entropy"]
        + 0.4 * expected["decentralization"]
    )
    assert float(ppo.total_loss(terms).detach()) == pytest.approx(total, rel=1e-4, abs=1e-6)


def test_without_lambda_demos_has_no_decentralization_term():
    policy, storage = tiny_update_setup()
    scaled_outputs(policy)
    ppo = PPO(policy, PPOConfig(**COEFS), DemosConfig(weight=0.0).extra_loss())
    batch = first_minibatch(storage)
    terms = ppo.minibatch_losses(batch)
    assert "decentralization" not in terms
    expected = hand_terms(policy, batch, clip=0.25, p=2.0)
    rl = expected["surrogate"] + 0.7 * expected["value"] - 0.3 * expected["entropy"]
    assert float(ppo.total_loss(terms).detach()) == pytest.approx(rl, rel=1e-4, abs=1e-6)


@pytest.mark.parametrize("name", ["ppo", "mappo"])
def test_the_baselines_have_no_decentralization_term(name):
    entry = algorithm(name)
    actor = entry.make_actor(
        {"A": [0, 1, 2], "B": [3, 4]}, {"A": [0], "B": [1, 2]}, 5, 3, (16, 8), 1.0
    )
    policy, storage = tiny_update_setup(actor=actor)
    ppo = PPO(policy, PPOConfig(), entry.extra_loss(None))
    terms = ppo.minibatch_losses(first_minibatch(storage))
    assert set(terms) == {"surrogate", "value", "entropy", "kl"}


def off_branch_norm(policy, storage):
    with torch.no_grad():
        obs = storage.obs.reshape(-1, storage.obs.shape[-1])
        return float(
            decentralization_loss(
                policy.actor.branch_outputs(obs), policy.actor.branch_motors, p=2.0
            )
        )


@pytest.mark.parametrize("lam", [0.0, 100.0])
def test_an_update_with_a_large_lambda_shrinks_the_off_branch_outputs(lam):
    policy, storage = tiny_update_setup()
    scaled_outputs(policy)
    before = off_branch_norm(policy, storage)
    config = PPOConfig(desired_kl=0.0, learning_rate=3e-3, epochs=4)
    PPO(policy, config, DemosConfig(weight=lam).extra_loss()).update(
        storage, torch.Generator().manual_seed(0)
    )
    after = off_branch_norm(policy, storage)
    if lam:
        assert after < 0.8 * before  # J_de dominates: off-branch outputs pulled to zero
    else:
        assert after > 0.9 * before  # RL alone does not pull them to zero


# -- the update loop ---------------------------------------------------------------------------


def record_steps(ppo, monkeypatch):
    """Records, at every optimizer step, the learning rate and the gradient norm it applies."""
    steps = []
    step = ppo.optimizer.step

    def recording_step(*args, **kwargs):
        grads = [p.grad for p in ppo.actor_critic.parameters() if p.grad is not None]
        norm = float(torch.linalg.vector_norm(torch.stack([g.norm() for g in grads])))
        steps.append((ppo.optimizer.param_groups[0]["lr"], norm))
        return step(*args, **kwargs)

    monkeypatch.setattr(ppo.optimizer, "step", recording_step)
    return steps


def stub_kl(monkeypatch, value):
    monkeypatch.setattr(ppo_module, "gaussian_kl", lambda *args: torch.tensor(value))


def test_optimizer_starts_with_the_configured_rate_and_weight_decay():
    policy, _ = tiny_update_setup()
    ppo = PPO(policy, PPOConfig(learning_rate=2e-4, weight_decay=0.03))
    assert ppo.learning_rate == 2e-4
    assert ppo.optimizer.param_groups[0]["lr"] == 2e-4
    assert ppo.optimizer.param_groups[0]["weight_decay"] == 0.03


@pytest.mark.parametrize(("kl", "factor"), [(1.0, 1 / 1.5), (0.001, 1.5), (0.01, 1.0)])
def test_adaptive_rate_changes_before_every_minibatch_step(kl, factor, monkeypatch):
    stub_kl(monkeypatch, kl)
    policy, storage = tiny_update_setup()
    ppo = PPO(policy, PPOConfig(learning_rate=1e-3, desired_kl=0.01, epochs=2, minibatches=2))
    steps = record_steps(ppo, monkeypatch)
    losses = ppo.update(storage, torch.Generator().manual_seed(0))
    expected = [1e-3 * factor**k for k in range(1, 5)]
    assert [lr for lr, _ in steps] == pytest.approx(expected)
    assert losses["learning_rate"] == pytest.approx(expected[-1])
    assert losses["loss/kl"] == pytest.approx(kl)
    # the next update goes on from the adapted rate, within the schedule's bounds
    ppo.update(storage, torch.Generator().manual_seed(1))
    assert ppo.learning_rate == pytest.approx(min(1e-2, 1e-3 * factor**8))


def test_a_real_large_kl_shrinks_the_rate_every_minibatch(monkeypatch):
    # stored means 10 away from the policy's: KL ~ 3 * 10^2 / 2, far over twice 0.01
    policy, storage = tiny_update_setup(mean_shift=10.0)
    ppo = PPO(policy, PPOConfig(learning_rate=1e-3, epochs=2, minibatches=2))
    steps = record_steps(ppo, monkeypatch)
    losses = ppo.update(storage, torch.Generator().manual_seed(0))
    assert [lr for lr, _ in steps] == pytest.approx([1e-3 / 1.5**k for k in range(1, 5)])
    assert losses["loss/kl"] > 100


def test_without_a_kl_target_the_rate_is_fixed(monkeypatch):
    stub_kl(monkeypatch, 1.0)
    policy, storage = tiny_update_setup()
    ppo = PPO(policy, PPOConfig(learning_rate=1e-3, desired_kl=0.0, epochs=2, minibatches=2))
    steps = record_steps(ppo, monkeypatch)
    losses = ppo.update(storage, torch.Generator().manual_seed(0))
    assert [lr for lr, _ in steps] == [1e-3] * 4
    assert losses["learning_rate"] == 1e-3 and ppo.learning_rate == 1e-3


def test_every_step_applies_a_clipped_gradient(monkeypatch):
    policy, storage = tiny_update_setup()
    ppo = PPO(policy, PPOConfig(max_grad_norm=0.05, epochs=2, minibatches=2))
    steps = record_steps(ppo, monkeypatch)
    ppo.update(storage, torch.Generator().manual_seed(0))
    # the raw gradients here are far larger than 0.05, so every step is clipped to it
    assert [norm for _, norm in steps] == pytest.approx([0.05] * 4, rel=1e-3)


def test_update_reports_the_mean_of_each_term_over_its_minibatches(monkeypatch):
    policy, storage = tiny_update_setup()
    ppo = PPO(policy, PPOConfig(epochs=2, minibatches=3))
    seen = []
    losses_of = ppo.minibatch_losses

    def recording(batch):
        terms = losses_of(batch)
        seen.append({name: float(value.detach()) for name, value in terms.items()})
        return terms

    monkeypatch.setattr(ppo, "minibatch_losses", recording)
    losses = ppo.update(storage, torch.Generator().manual_seed(0))
    assert len(seen) == 6
    for name in seen[0]:
        expected = sum(terms[name] for terms in seen) / 6
        assert losses[f"loss/{name}"] == pytest.approx(expected, rel=1e-6), name
    assert losses["action_std"] == pytest.approx(float(policy.actor.log_std.detach().exp().mean()))
    assert losses["action_std"] != pytest.approx(1.0)  # the std was trained


# -- rollout and update agree ------------------------------------------------------------------


@pytest.mark.parametrize("precision", ["float32", "bfloat16"])
@pytest.mark.parametrize("algo", ["demos", "ppo", "mappo"])
def test_before_the_first_step_the_update_sees_the_rollout_policy(
    algo, precision, tmp_path, monkeypatch
):
    """Ratio exp(log pi - log pi_old) = 1 and KL = 0 on a real rollout's first minibatch: the
    update evaluates the same policy on the same inputs as the rollout did."""
    flags = {
        "runner.num_envs": 16,
        "runner.total_steps": 24 * 16,
        "runner.progress": False,
        "runner.precision": precision,
    }
    config = train_config.resolve(algo, "quadruped_flat", flags=flags, assignments={})
    trainer = Trainer(config, tmp_path / "run")
    try:
        assert trainer.bfloat16 is (precision == "bfloat16")
        trainer.collector.collect()
    finally:
        trainer.close()
    ratios = []
    surrogate = ppo_module.surrogate_loss

    def recording(log_probs, old_log_probs, advantages, clip):
        ratios.append(torch.exp(log_probs - old_log_probs).detach())
        return surrogate(log_probs, old_log_probs, advantages, clip)

    per_agent = ppo_module.per_agent_surrogate_loss

    def recording_per_agent(log_probs, old_log_probs, motors, advantages, clip):
        ratios.append(torch.exp((log_probs - old_log_probs) @ motors.T).detach())
        return per_agent(log_probs, old_log_probs, motors, advantages, clip)

    monkeypatch.setattr(ppo_module, "surrogate_loss", recording)
    monkeypatch.setattr(ppo_module, "per_agent_surrogate_loss", recording_per_agent)
    batch = next(trainer.storage.minibatches(4, 1, torch.Generator().manual_seed(0)))
    terms = trainer.ppo.minibatch_losses(batch)
    (ratio,) = ratios
    agents = 4 if algo == "mappo" else None  # mappo: one ratio per leg
    assert ratio.shape == ((96,) if agents is None else (96, agents))
    # the rollout's log-prob comes from the noise, the update's from (a - mu) / sigma: they
    # differ by float32 rounding only (measured 4e-6 in both precisions: bfloat16 runs the
    # same bfloat16 products in both passes); a bfloat16 rollout with a float32 update
    # differs by 2e-4 to 6e-4 (measured), which this tolerance catches
    torch.testing.assert_close(ratio, torch.ones_like(ratio), atol=5e-5, rtol=0)
    assert abs(float(terms["kl"])) < 1e-6


def test_the_per_agent_surrogate_clips_each_agents_own_ratio():
    new = torch.tensor([[0.1, 0.3, -0.2], [0.0, -0.6, 0.5]])
    old = torch.zeros(2, 3)
    agents = torch.tensor([[1.0, 0.0, 0.0], [0.0, 1.0, 1.0]])  # A: motor 0, B: motors 1 and 2
    advantages = torch.tensor([1.0, -2.0])
    clip = 0.2
    expected = 0.0
    for b in range(2):
        for motors in ([0], [1, 2]):
            ratio = math.exp(float(new[b, motors].sum()))
            clipped = min(max(ratio, 1 - clip), 1 + clip)
            expected += min(ratio * advantages[b].item(), clipped * advantages[b].item())
    got = ppo_module.per_agent_surrogate_loss(new, old, agents, advantages, clip)
    assert float(got) == pytest.approx(-expected / 4)
    # one agent over every motor is the joint ratio
    joint = surrogate_loss(new.sum(dim=1), old.sum(dim=1), advantages, clip)
    one = ppo_module.per_agent_surrogate_loss(new, old, torch.ones(1, 3), advantages, clip)
    assert float(one) == pytest.approx(float(joint))


def test_ppo_with_agent_motors_uses_the_per_agent_surrogate(monkeypatch):
    policy, storage = tiny_update_setup()
    agents = torch.tensor([[1.0, 0.0, 0.0], [0.0, 1.0, 1.0]])
    seen = []
    original = ppo_module.per_agent_surrogate_loss

    def recording(new, old, motors, advantages, clip):
        seen.append(motors)
        batch = first_minibatch(storage)
        stored = torch.distributions.Normal(batch["means"], batch["stds"])
        torch.testing.assert_close(old.sum(dim=1), stored.log_prob(batch["actions"]).sum(dim=1))
        return original(new, old, motors, advantages, clip)

    monkeypatch.setattr(ppo_module, "per_agent_surrogate_loss", recording)
    PPO(policy, PPOConfig(**COEFS), agent_motors=agents).minibatch_losses(first_minibatch(storage))
    assert len(seen) == 1 and torch.equal(seen[0], agents)
    PPO(policy, PPOConfig(**COEFS)).minibatch_losses(first_minibatch(storage))
    assert len(seen) == 1  # no agent motors: the joint ratio


def test_the_ratio_setting_and_the_algorithms_default():
    assert algorithm("mappo").uses_per_agent_ratio("auto")
    assert not algorithm("mappo").uses_per_agent_ratio("joint")
    assert not algorithm("demos").uses_per_agent_ratio("auto")
    assert algorithm("ppo").uses_per_agent_ratio("per_agent")
    with pytest.raises(ValueError, match="ratio must be one of auto, joint, per_agent"):
        PPOConfig(ratio="both")
