"""One shared-reward trainer for demos, ppo and mappo: collect, advantages, update, log, save.

The loop runs through the batched multi-agent API (`BatchedMultiAgentEnv`): per-agent
observations in, per-agent actions out, one shared reward, the privileged state for the critic.
A run directory holds config.yaml, checkpoints/, metrics.csv and plots/.
"""

from __future__ import annotations

import shutil
import time
from pathlib import Path
from typing import Any

import numpy as np
import torch
import yaml
from tqdm import tqdm

from mademos import checkpoint
from mademos.algos.acceleration import (
    Compiled,
    network_precision,
    torch_threads,
    use_bfloat16,
)
from mademos.algos.actors import DemosActor
from mademos.algos.demos import ConnectionMeter, relative_strength
from mademos.algos.ppo import PPO
from mademos.algos.storage import RolloutStorage
from mademos.config import to_dict
from mademos.envs.multiagent import BatchedMultiAgentEnv
from mademos.envs.registry import make
from mademos.errors import ConfigError
from mademos.loggers import CsvLogger, WandbLogger
from mademos.plots import connection_column, connection_grid, learning_curve, read_metrics
from mademos.policies import ACTION_MODES, ActionSplitter, make_policy
from mademos.train_config import COMPILE_MIN_ITERATIONS, TrainConfig


def pick_device(name: str) -> torch.device:
    if name == "auto":
        return torch.device("cuda" if torch.cuda.is_available() else "cpu")
    if name == "cuda" and not torch.cuda.is_available():
        raise ConfigError("runner.device is 'cuda' but no GPU is available")
    return torch.device(name)


def make_env(
    config: TrainConfig, num_envs: int | None = None, **overrides: Any
) -> BatchedMultiAgentEnv:
    """The run's multi-agent env (its env config plus `overrides`)."""
    env_overrides = {**config.env_config, **overrides}
    env = make(
        config.env,
        num_envs=num_envs or config.runner.num_envs,
        seed=config.runner.seed,
        **env_overrides,
    )
    return BatchedMultiAgentEnv(env, ACTION_MODES[config.algo])


class EpisodeTracker:
    """Per-robot returns and lengths; statistics of the episodes that ended this iteration."""

    def __init__(self, num_envs: int):
        self.returns = np.zeros(num_envs)
        self.lengths = np.zeros(num_envs, dtype=np.int64)
        self.clear()

    def clear(self) -> None:
        self.finished_returns: list[float] = []
        self.finished_lengths: list[int] = []
        self.fell = 0
        self.timed_out = 0

    def step(self, reward: np.ndarray, terminated: np.ndarray, truncated: np.ndarray) -> None:
        self.returns += reward
        self.lengths += 1
        done = np.flatnonzero(terminated | truncated)
        if len(done):
            self.finished_returns += self.returns[done].tolist()
            self.finished_lengths += self.lengths[done].tolist()
            self.fell += int(terminated[done].sum())
            self.timed_out += int((truncated[done] & ~terminated[done]).sum())
            self.returns[done] = 0.0
            self.lengths[done] = 0

    def summary(self) -> dict[str, float]:
        count = len(self.finished_returns)
        nan = float("nan")
        return {
            "episodes": float(count),
            "episode_return": float(np.mean(self.finished_returns)) if count else nan,
            "episode_length": float(np.mean(self.finished_lengths)) if count else nan,
            "fall_rate": self.fell / count if count else nan,
            "timeout_rate": self.timed_out / count if count else nan,
        }


class Trainer:
    """Trains `config.algo` on `config.env`, writing into `run_dir`.

    Args:
        config: the resolved training config.
        run_dir: the run directory (created; for a resume, the existing one).
        resume: continue from run_dir/checkpoints/last.pt.
    """

    def __init__(self, config: TrainConfig, run_dir: Path, resume: bool = False):
        self.config, self.run_dir = config, Path(run_dir)
        r = config.runner
        if r.torch_threads:
            torch.set_num_threads(r.torch_threads)
        torch.manual_seed(r.seed)
        self.device = pick_device(r.device)
        self.env = make_env(config)
        self.policy = make_policy(config, self.env).to(self.device)
        steps = config.ppo.steps_per_env
        self.batch_steps = steps * r.num_envs
        self.iterations = -(-r.total_steps // self.batch_steps)
        self.bfloat16 = use_bfloat16(r.precision, self.device)
        compile = r.compile and self.iterations >= COMPILE_MIN_ITERATIONS
        self.ppo = PPO(self.policy, config.ppo, self.bfloat16, compile)
        self.agent_means = Compiled(self._agent_means, compile)
        # compiled for the one pass over a whole rollout's states; other batches vary in size
        self.rollout_values = Compiled(self.values, compile)
        self.splitter = ActionSplitter(self.env, self.device)
        self.generator = torch.Generator().manual_seed(r.seed)
        self.storage = RolloutStorage(
            steps,
            r.num_envs,
            self.env.layout.global_dim,
            self.env.state_dim,
            self.env.robot.num_motors,
            self.device,
        )
        self.iteration = 0
        self.episodes = EpisodeTracker(r.num_envs)
        actor = self.policy.actor
        self.connection_meter = (
            ConnectionMeter(actor.branch_motors, config.ppo.demos_p)
            if isinstance(actor, DemosActor)
            else None
        )
        self.checkpoints = self.run_dir / "checkpoints"
        self.metrics = CsvLogger(self.run_dir / "metrics.csv")
        self.wandb_id: str | None = None
        self.obs: np.ndarray
        if resume:
            self._restore(checkpoint.load(self.checkpoints / "last.pt"))
        else:
            self.run_dir.mkdir(parents=True, exist_ok=True)
            (self.run_dir / "config.yaml").write_text(
                yaml.safe_dump(to_dict(config), sort_keys=False)
            )
            observations, _ = self.env.reset(seed=r.seed)
            self.obs = self.env.merge(observations)
        self.wandb = (
            WandbLogger(self.run_dir, self.run_dir.name, to_dict(config), self.wandb_id)
            if r.logger == "wandb"
            else None
        )
        if self.wandb is not None:
            self.wandb_id = self.wandb.run_id

    # -- the loop ------------------------------------------------------------------------------

    def train(self) -> Path:
        """Runs the remaining iterations; returns the run directory."""
        bar = tqdm(
            total=self.iterations * self.batch_steps,
            initial=self.iteration * self.batch_steps,
            unit="step",
            unit_scale=True,
            dynamic_ncols=True,
            disable=not self.config.runner.progress,
        )
        if self.agent_means.compiled:
            bar.set_postfix_str("compiling the networks (once, about 15 s)")
        try:
            while self.iteration < self.iterations:
                row = self.run_iteration()
                bar.update(self.batch_steps)
                bar.set_postfix(
                    reward=f"{row['reward']:.3f}", steps_per_s=f"{row['steps_per_s']:,.0f}"
                )
                if (
                    self.iteration % self.config.runner.save_interval == 0
                    or self.iteration == self.iterations
                ):
                    self.save()
        except KeyboardInterrupt:
            # stopped by the user or SIGTERM: keep the work done since the last checkpoint
            self.save()
            raise
        finally:
            bar.close()
            if self.wandb is not None:
                self.wandb.close()
        self.make_plots()
        return self.run_dir

    def run_iteration(self) -> dict[str, float]:
        """One collect + update; logs and returns the metrics row."""
        start = time.perf_counter()
        sums = self.collect()
        collect_time = time.perf_counter() - start
        losses = self.ppo.update(self.storage, self.generator)
        update_time = time.perf_counter() - start - collect_time
        self.iteration += 1
        row = {
            "iteration": float(self.iteration),
            "env_steps": float(self.iteration * self.batch_steps),
            "collect_s": collect_time,
            "update_s": update_time,
            **sums,
            **self.episodes.summary(),
            **losses,
            **self.connections(),
        }
        # everything an iteration costs but writing the row out
        row["steps_per_s"] = self.batch_steps / (time.perf_counter() - start)
        self.metrics.log(row)
        if self.wandb is not None:
            self.wandb.log(row, step=int(row["env_steps"]))
        return row

    def collect(self) -> dict[str, float]:
        """Fills the rollout storage; returns per-step means of the reward and its terms."""
        env, policy, ppo = self.env, self.policy, self.config.ppo
        sums: dict[str, float] = {}
        self.episodes.clear()
        if self.connection_meter is not None:
            self.connection_meter.reset()
        with torch_threads(self.config.runner.rollout_threads):
            for _ in range(ppo.steps_per_env):
                self._rollout_step(sums)
        # the critic does not change during a rollout: one pass over all its states
        states = self.storage.states
        values = self.rollout_values(states.reshape(-1, states.shape[-1]))
        self.storage.values.copy_(values.reshape(states.shape[:2]))
        state = torch.as_tensor(env.state(), device=self.device)
        last_values = self.values(policy.state_normalizer(state))
        self.storage.finish(last_values, ppo.gamma, ppo.lam)
        return {name: total / ppo.steps_per_env for name, total in sums.items()}

    def _rollout_step(self, sums: dict[str, float]) -> None:
        """Acts with the current policy for one control step of every robot and stores it."""
        env, policy = self.env, self.policy
        obs = torch.as_tensor(self.obs, dtype=torch.float32, device=self.device)
        state = torch.as_tensor(env.state(), device=self.device)
        with torch.no_grad():
            # eager: torch.compile loses in-place updates of the 0-dim float64 count
            policy.update_normalizers(obs, state)
            obs_n, state_n = policy.normalize(obs, state)
        agent_means = self.agent_means(obs_n)
        with torch.no_grad():
            if self.connection_meter is not None:
                self.connection_meter.add(torch.stack(list(agent_means.values()), dim=1))
            mean = self.splitter.combine(agent_means)
            std = policy.actor.log_std.exp().expand_as(mean)
            distribution = torch.distributions.Normal(mean, std, validate_args=False)
            action = distribution.sample()
            log_prob = distribution.log_prob(action).sum(dim=-1)
        observations, rewards, terminations, truncations, infos = env.step(
            self.splitter.split(action, mean, agent_means)
        )
        agent = env.agents[0]
        reward, info = rewards[agent], infos[agent]
        terminated, truncated = terminations[agent], truncations[agent]
        self.episodes.step(reward, terminated, truncated)
        bootstrapped = reward + self._timeout_values(info, terminated, truncated)
        self.storage.add(
            obs=obs_n,
            states=state_n,
            actions=action,
            means=mean,
            stds=std,
            log_probs=log_prob,
            rewards=torch.as_tensor(bootstrapped, dtype=torch.float32, device=self.device),
            dones=torch.as_tensor(terminated | truncated, dtype=torch.float32, device=self.device),
        )
        self.obs = env.merge(observations)
        self._accumulate(sums, reward, info)

    def _agent_means(self, obs: torch.Tensor) -> dict[str, torch.Tensor]:
        """{agent: action mean [N, m_i]} (float32) from normalized observations [N, D]."""
        with torch.no_grad(), network_precision(self.device, self.bfloat16):
            return {a: m.float() for a, m in self.policy.actor.agent_means(obs).items()}

    def values(self, states: torch.Tensor) -> torch.Tensor:
        """V(s) [B] (float32) from normalized privileged states [B, S]."""
        with torch.no_grad(), network_precision(self.device, self.bfloat16):
            return self.policy.critic(states).float()

    def _timeout_values(
        self, info: dict, terminated: np.ndarray, truncated: np.ndarray
    ) -> np.ndarray:
        """gamma * V(final state) for robots whose episode was cut by the time limit: the
        return continues past a timeout, so it is bootstrapped rather than ended."""
        extra = np.zeros(len(terminated))
        if "done_ids" not in info:
            return extra
        ids = info["done_ids"]
        cut = truncated[ids] & ~terminated[ids]
        if cut.any():
            final = torch.as_tensor(info["final_state"][cut], device=self.device)
            values = self.values(self.policy.state_normalizer(final)).cpu().numpy()
            extra[ids[cut]] = self.config.ppo.gamma * values
        return extra

    @staticmethod
    def _accumulate(sums: dict[str, float], reward: np.ndarray, info: dict) -> None:
        values = {
            "reward": reward.mean(),
            "forward_velocity": info["forward_velocity"].mean(),
            "target_velocity": info["target_velocity"].mean(),
            "diverged": float(info["diverged"]),
            **{f"reward/{k}": v.mean() for k, v in info["reward_terms"].items()},
        }
        if "terrain_level" in info:
            values["terrain_level"] = info["terrain_level"].mean()
        for name, value in values.items():
            sums[name] = sums.get(name, 0.0) + float(value)

    def connections(self) -> dict[str, float]:
        """DEMOS, over this iteration's rollout and the policy that collected it: C_ij
        (`strength/i->j`), C_ij / C_jj (`connection/i->j`, i != j) and, for motors on several
        branches, S_im (`motor_strength/i->m`)."""
        meter, actor = self.connection_meter, self.policy.actor
        if meter is None:
            return {}
        strength = meter.strength()
        relative = relative_strength(strength).cpu().numpy()
        motors = meter.motor().cpu().numpy()
        strength = strength.cpu().numpy()
        agents, names = actor.agents, self.env.robot.motors
        shared = np.flatnonzero(actor.branch_motors.sum(dim=0).cpu().numpy() > 1)
        row = {
            f"strength/{a}->{b}": float(strength[i, j])
            for i, a in enumerate(agents)
            for j, b in enumerate(agents)
        }
        row.update(
            {
                connection_column(a, b): float(relative[i, j])
                for i, a in enumerate(agents)
                for j, b in enumerate(agents)
                if i != j
            }
        )
        row.update(
            {
                f"motor_strength/{a}->{names[m]}": float(motors[i, m])
                for i, a in enumerate(agents)
                for m in shared
            }
        )
        return row

    # -- checkpoints ---------------------------------------------------------------------------

    def save(self) -> Path:
        """Writes checkpoints/iter_XXXXXX.pt and last.pt atomically; keeps the last few."""
        payload = {
            "iteration": self.iteration,
            "env_steps": self.iteration * self.batch_steps,
            "config": to_dict(self.config),
            "policy": self.policy.state_dict(),
            "optimizer": self.ppo.optimizer.state_dict(),
            "learning_rate": self.ppo.learning_rate,
            "env": self.env.state_dict(),
            "obs": self.obs,
            "episodes": {"returns": self.episodes.returns, "lengths": self.episodes.lengths},
            "torch_rng": torch.get_rng_state(),
            "generator": self.generator.get_state(),
            "wandb_id": self.wandb_id,
        }
        path = self.checkpoints / f"iter_{self.iteration:06d}.pt"
        checkpoint.save_atomic(payload, path)
        tmp = self.checkpoints / ".last.pt.copy"
        shutil.copyfile(path, tmp)
        tmp.replace(self.checkpoints / "last.pt")
        kept = sorted(self.checkpoints.glob("iter_*.pt"))
        for old in kept[: -self.config.runner.keep_checkpoints]:
            old.unlink()
        return path

    def _restore(self, payload: dict[str, Any]) -> None:
        self.policy.load_state_dict(payload["policy"])
        self.ppo.optimizer.load_state_dict(payload["optimizer"])
        self.ppo.learning_rate = payload["learning_rate"]
        self.env.load_state_dict(payload["env"])
        self.obs = payload["obs"]
        self.episodes.returns[:] = payload["episodes"]["returns"]
        self.episodes.lengths[:] = payload["episodes"]["lengths"]
        torch.set_rng_state(payload["torch_rng"])
        self.generator.set_state(payload["generator"])
        self.iteration = int(payload["iteration"])
        self.wandb_id = payload.get("wandb_id")
        self.metrics.truncate_after(self.iteration)

    # -- plots ---------------------------------------------------------------------------------

    def make_plots(self) -> None:
        metrics = read_metrics(self.run_dir / "metrics.csv")
        plots = self.run_dir / "plots"
        plots.mkdir(exist_ok=True)
        label = f"{self.config.algo} on {self.config.env}"
        learning_curve({label: metrics}, plots / "learning_curve.png", title=label)
        if isinstance(self.policy.actor, DemosActor):
            connection_grid(
                metrics,
                self.policy.actor.agents,
                plots / "connection_strength.png",
                self.config.connection_threshold,
            )

    def close(self) -> None:
        self.env.close()
