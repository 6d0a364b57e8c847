"""One shared-reward trainer for demos, ppo and mappo: collect, advantages, update, log, save.

The loop runs through the batched multi-agent API (`BatchedMultiAgentEnv`): per-agent
observations in, per-agent actions out, one shared reward, the privileged state for the critic.
What it writes, and where, is `RunDir`'s.
"""

from __future__ import annotations

import dataclasses
import sys
import time
from pathlib import Path
from typing import Any

import torch
from tqdm import tqdm

from mademos.algos.decoupling import decouple
from mademos.algos.demos import relative_strength
from mademos.algos.freezing import FrozenBranches
from mademos.algos.ppo import PPO
from mademos.algos.registry import algorithm
from mademos.algos.storage import RolloutStorage
from mademos.algos.torch_runtime import use_bfloat16
from mademos.config import to_dict
from mademos.envs.multiagent import BatchedMultiAgentEnv
from mademos.errors import ConfigError
from mademos.training import checkpoint
from mademos.training.collector import RolloutCollector
from mademos.training.distributed import Group
from mademos.training.init_from import start_from
from mademos.training.loggers import CsvLogger, SafeLogger, TensorBoardLogger, WandbLogger
from mademos.training.old_records import (
    upgrade_collector_state,
    upgrade_env_state,
    upgrade_policy_state,
)
from mademos.training.plots import connection_grid, learning_curve, read_metrics
from mademos.training.policy_for_env import make_actor_critic
from mademos.training.progress_line import EpisodeLine, SlowUpdates
from mademos.training.run_dir import RunDir
from mademos.training.run_env import run_env
from mademos.training.stop_signals import StopRequest
from mademos.training.train_config import (
    COMPILE_MIN_ITERATIONS,
    RunRecord,
    TrainConfig,
    small_batch_threads,
)


def pick_device(name: str) -> torch.device:
    if name == "auto":
        return torch.device("cuda" if torch.cuda.is_available() else "cpu")
    if name == "cuda" and not torch.cuda.is_available():
        raise ConfigError("runner.device is 'cuda' but no GPU is available")
    return torch.device(name)


class Trainer:
    """Trains `config.algo` on `config.env`, writing into `run_dir`; a new run's config gets
    its `record` (version, commit) here.

    Args:
        config: the resolved training config.
        run_dir: the run directory (created; for a resume, the existing one).
        resume: continue from run_dir/checkpoints/last.pt.
        group: the trainer processes of a data-parallel run (`torchrun`); default: the ones
            torchrun started, or this process alone. Every rank gets the same config and run
            directory; rank r seeds its robots and noise with seed + r, and only rank 0
            writes. Iterations count the steps of all ranks' robots.
        env: the env to train in, as `run_env(config)` builds it (the trainer closes it);
            default: built here, each process's physics threads its share of the cores.
    """

    def __init__(
        self,
        config: TrainConfig,
        run_dir: Path,
        resume: bool = False,
        group: Group | None = None,
        env: BatchedMultiAgentEnv | None = None,
    ):
        if not resume:
            config = dataclasses.replace(config, record=RunRecord.now())
        self.device = pick_device(config.runner.device)
        self.group = group or Group.from_environment(self.device.type)
        self.config, self.run_dir, self.files = config, Path(run_dir), RunDir(run_dir)
        r = config.runner
        # several processes on a machine each take their share of its cores (not recorded:
        # the run resumes on any machine)
        share = self.group.threads() if self.group.parallel else 0
        threads = r.torch_threads or share or small_batch_threads(config)
        if threads:
            torch.set_num_threads(threads)
        torch.manual_seed(r.seed)
        self.seed = r.seed + self.group.rank
        self.algorithm = algorithm(config.algo)
        if env is None:
            sim_share = {"sim": {"nthread": min(config.env.sim.nthread, share)}} if share else {}
            env = run_env(config, **sim_share)
        self.env = env
        self.actor_critic = make_actor_critic(config, self.env).to(self.device)
        self.frozen: FrozenBranches | None = None
        if config.init.from_run is not None and not resume:
            start_from(self.actor_critic, config)
            self._freeze()
        self.group.broadcast_module(self.actor_critic)
        if self.group.rank:  # every other rank its own action noise (rank 0 goes on as one process)
            torch.manual_seed(self.seed)
        steps = config.ppo.steps_per_env
        self.batch_steps = steps * r.num_envs * self.group.world_size
        self.iterations = -(-r.total_steps // self.batch_steps)
        self.bfloat16 = use_bfloat16(r.precision, self.device)
        compiled = r.compile and self.iterations >= COMPILE_MIN_ITERATIONS
        self._make_learner(compiled)
        self.iteration = 0
        self.metrics = CsvLogger(self.files.metrics_path)
        self.wandb_id: str | None = None
        self.stopped = False  # train() returned early on a stop request
        if resume:
            last = self.files.checkpoint("last")
            self._restore(checkpoint.load(last), last)
            self._freeze()
        else:
            if self.group.is_main:
                self.files.create()
            self.collector.reset(self.seed)
        if self.group.is_main:  # on resume too: a --set given then changes what the run is
            self.files.write_config(to_dict(self.config))
        self.loggers: list[SafeLogger] = self._open_loggers() if self.group.is_main else []
        if not resume:
            self.save()  # iteration 0: a run stopped before its first save still resumes

    def _make_learner(self, compiled: bool) -> None:
        """PPO (with the algorithm's extra term), the rollout storage and the collector."""
        config, r = self.config, self.config.runner
        per_agent = self.algorithm.uses_per_agent_ratio(config.ppo.ratio)
        self.ppo = PPO(
            self.actor_critic,
            config.ppo,
            self.algorithm.extra_loss(config.demos),
            self._agent_motors() if per_agent else None,
            self.bfloat16,
            compiled,
            after_step=self._keep_frozen,
            sync=self.group if self.group.parallel else None,
        )
        self.generator = torch.Generator().manual_seed(self.seed)
        self.storage = RolloutStorage(
            config.ppo.steps_per_env,
            r.num_envs,
            self.env.layout.global_dim,
            self.env.state_dim,
            self.env.robot.num_motors,
            self.device,
        )
        self.collector = RolloutCollector(
            self.env,
            self.actor_critic,
            self.storage,
            config.ppo,
            self.device,
            self.bfloat16,
            compiled,
            r.rollout_threads,
            self.algorithm.connection_meter(self.actor_critic.actor, config.demos),
        )

    # -- the loop ------------------------------------------------------------------------------

    def train(self) -> Path:
        """Runs the remaining iterations; returns the run directory.

        SIGINT or SIGTERM stops it at the next iteration boundary with a checkpoint there
        (`stopped` is then true), so that a resumed run continues exactly; a second signal
        stops at once, keeping the last checkpoint.
        """
        bar = tqdm(
            total=self.iterations * self.batch_steps,
            initial=self.iteration * self.batch_steps,
            desc=self.run_dir.name,
            unit="step",
            unit_scale=True,
            dynamic_ncols=True,
            disable=not (self.config.runner.progress and self.group.is_main),
        )
        episodes, slow = EpisodeLine(), SlowUpdates(torch.get_num_threads())
        if self.collector.act.compiled:
            bar.set_postfix_str("compiling the networks (once, about 15 s)")
        try:
            with StopRequest() as stop:
                while self.iteration < self.iterations and not self.group.any(stop.requested):
                    row = self.run_iteration()
                    bar.update(self.batch_steps)
                    bar.set_postfix_str(episodes.said(row))
                    warning = slow.check(row) if self.group.is_main else None
                    if warning is not None:
                        bar.write(warning, file=sys.stderr)
                    stopping = self.group.any(stop.requested)
                    if (
                        stopping
                        or self.iteration % self.config.runner.save_interval == 0
                        or self.iteration == self.iterations
                    ):
                        self.save()
                self.stopped = self.group.any(stop.requested)
        finally:
            bar.close()
            for logger in self.loggers:
                logger.close()
        if not self.stopped and self.group.is_main:
            self.make_plots()
        return self.run_dir

    def run_iteration(self) -> dict[str, float]:
        """One collect + update; logs and returns the metrics row."""
        start = time.perf_counter()
        normalizers = self._normalizer_states()
        sums = self.collector.collect()
        self._fold_normalizers(normalizers)
        collect_time = time.perf_counter() - start
        losses = self.ppo.update(self.storage, self.generator)
        update_time = time.perf_counter() - start - collect_time
        self.iteration += 1
        self._decouple_when_due()
        row = {
            "iteration": float(self.iteration),
            "env_steps": float(self.env_steps),
            "collect_s": collect_time,
            "update_s": update_time,
            **sums,
            **self.collector.episodes.summary(),
            **losses,
            **self.collector.connections(),
        }
        # everything an iteration costs but writing the row out
        row["steps_per_s"] = (
            self.batch_steps / self.group.world_size / (time.perf_counter() - start)
        )
        row = self.group.reduce_row(row)
        if not self.group.is_main:
            return row
        self.metrics.log(row)
        for logger in self.loggers:
            logger.log(row, step=int(row["env_steps"]))
        return row

    def _agent_motors(self) -> torch.Tensor:
        """[agents, n] 1 where a motor is in the agent's action (its action mode's)."""
        index = self.env.actions.motor_index
        motors = torch.zeros(len(index), self.env.robot.num_motors, device=self.device)
        for i, agent in enumerate(self.env.agents):
            motors[i, index[agent]] = 1.0
        return motors

    def _decouple_when_due(self) -> None:
        """Cuts the weak connections once, in the iteration that crosses `decouple_at`, from
        the connection strengths of the rollout it collected; the mask then stays (it is part
        of the networks' state, so a resumed run keeps it)."""
        at = self.config.demos.decouple_at if self.config.demos else 0
        if not at or not (self.iteration - 1) * self.batch_steps < at <= self.env_steps:
            return
        actor, meter = self.actor_critic.actor, self.collector.connection_meter
        result = decouple(
            relative_strength(meter.strength()),
            actor.branch_motors,
            self.config.demos.threshold,
            mask=actor.mask,
        )
        actor.mask.copy_(result.mask)
        self.group.broadcast_module(actor)  # every rank rank 0's mask (their rollouts differ)
        self._keep_frozen()

    def _open_loggers(self) -> list[SafeLogger]:
        """The loggers `runner.logger` names, besides metrics.csv (a wandb run keeps its id
        across resumes)."""
        names = self.config.runner.logger.split(",")
        loggers: list[SafeLogger] = []
        if "wandb" in names:
            wandb = WandbLogger(
                self.run_dir,
                self.run_dir.name,
                to_dict(self.config),
                self.wandb_id,
                self.config.runner.project,
            )
            self.wandb_id = wandb.run_id or self.wandb_id
            loggers.append(wandb)
        if "tensorboard" in names:
            loggers.append(TensorBoardLogger(self.run_dir))
        return loggers

    def _normalizer_states(self) -> dict[str, dict[str, torch.Tensor]] | None:
        """The normalizers' statistics before a rollout (with several processes)."""
        if not self.group.parallel:
            return None
        actor_critic = self.actor_critic
        return {
            "obs": {k: v.clone() for k, v in actor_critic.obs_normalizer.state_dict().items()},
            "state": {k: v.clone() for k, v in actor_critic.state_normalizer.state_dict().items()},
        }

    def _fold_normalizers(self, before: dict[str, dict[str, torch.Tensor]] | None) -> None:
        """Folds every rank's rollout into every rank's normalizers."""
        if before is None:
            return
        self.group.fold_normalizer(self.actor_critic.obs_normalizer, before["obs"])
        self.group.fold_normalizer(self.actor_critic.state_normalizer, before["state"])

    def _freeze(self) -> None:
        """Freezes the branches of `init.freeze` as they are now."""
        if self.config.init.freeze:
            self.frozen = FrozenBranches(self.actor_critic, self.config.init.freeze)

    def _keep_frozen(self) -> None:
        """Writes the frozen branches' policies back (after each optimizer step)."""
        if self.frozen is not None:
            self.frozen.restore()

    @property
    def env_steps(self) -> int:
        return self.iteration * self.batch_steps

    # -- checkpoints ---------------------------------------------------------------------------

    def save(self) -> Path | None:
        """Writes checkpoints/iter_XXXXXX.pt and last.pt atomically; keeps the last few.

        With several processes, rank 0 writes every rank's robots, collector and random
        state (`ranks`) into its checkpoint; the others write nothing (and return None)."""
        ranks = self.group.gather(self._rank_state())
        if not self.group.is_main:
            return None
        payload = {
            "iteration": self.iteration,
            "env_steps": self.env_steps,
            "config": to_dict(self.config),
            "policy": self.actor_critic.state_dict(),
            "optimizer": self.ppo.optimizer.state_dict(),
            "learning_rate": self.ppo.learning_rate,
            **ranks[0],
            "wandb_id": self.wandb_id,
        }
        if self.group.parallel:
            payload["ranks"] = ranks
        return self.files.save_checkpoint(
            payload, self.iteration, self.config.runner.keep_checkpoints
        )

    def _rank_state(self) -> dict[str, Any]:
        """What differs between ranks: their robots, collectors and random generators."""
        return {
            "env": self.env.env.state_dict(),
            "collector": self.collector.state_dict(),
            "torch_rng": torch.get_rng_state(),
            "generator": self.generator.get_state(),
        }

    def _restore(self, payload: dict[str, Any], path: Path) -> None:
        saved = payload.get("ranks", [payload])
        if len(saved) != self.group.world_size:
            raise ConfigError(
                f"{path}: the run was trained with {len(saved)} processes; resume it with "
                f"{len(saved)} (torchrun --nproc_per_node), not {self.group.world_size}"
            )
        own = saved[self.group.rank]
        with checkpoint.reading(path):
            self.actor_critic.load_state_dict(upgrade_policy_state(payload["policy"]))
            self.ppo.optimizer.load_state_dict(payload["optimizer"])
            self.ppo.learning_rate = payload["learning_rate"]
            self.env.env.load_state_dict(upgrade_env_state(own["env"]))
            self.collector.load_state_dict(upgrade_collector_state(own))
            torch.set_rng_state(own["torch_rng"])
            self.generator.set_state(own["generator"])
        self.iteration = int(payload["iteration"])
        self.wandb_id = payload.get("wandb_id")
        if self.group.is_main:
            self.metrics.truncate_after(self.iteration)

    # -- plots ---------------------------------------------------------------------------------

    def make_plots(self) -> None:
        metrics = read_metrics(self.files.metrics_path)
        label = f"{self.config.algo} on {self.config.env_name}"
        learning_curve({label: metrics}, self.files.plot("learning_curve.png"), title=label)
        if self.algorithm.measures_connections:
            connection_grid(
                metrics,
                self.actor_critic.actor.agents,
                self.files.plot("connection_strength.png"),
                self.config.demos.threshold,
            )

    def close(self) -> None:
        self.env.close()
