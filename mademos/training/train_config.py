"""The typed training config, resolved from defaults, YAML files and command-line overrides.

Resolution order (later wins): dataclass defaults (the paper's values; the algorithm's actor
sizes from `algos.registry`) -> the env file's `train:` section (e.g. a longer budget for a
robot that needs it) -> --config FILE -> --num-envs/--steps/--seed -> --set key=value.
No YAML file restates a default: `mademos config` prints the resolved whole.
The env's part (`env`, overridden as `--set env.terrain.min_step=...`) is resolved on top of
the registered env `env_name` once, here; a run records the result, so that loading or
resuming it never asks the registry again.
"""

from __future__ import annotations

import subprocess
from collections.abc import Mapping
from dataclasses import dataclass, field
from importlib import metadata
from pathlib import Path
from typing import Any

from mademos.algos.demos import DemosConfig
from mademos.algos.names import DEFAULT_ALGO
from mademos.algos.ppo import PPOConfig
from mademos.algos.registry import ALGORITHMS, algorithm
from mademos.algos.torch_runtime import PRECISIONS
from mademos.config import build, load_yaml, merge, set_dotted, to_dict
from mademos.defaults import DEFAULT_ENV, TRAIN_ROBOTS, TRAIN_STEPS
from mademos.envs.config import EnvConfig
from mademos.envs.registry import env_config, training_defaults
from mademos.errors import ConfigError
from mademos.training.old_records import upgrade_config

COMPILE_MIN_ITERATIONS = 200
LOGGERS = ("none", "csv", "wandb", "tensorboard")  # csv: metrics.csv, always written


@dataclass
class RunnerConfig:
    """The training loop.

    Attributes:
        num_envs: robots simulated together. The paper used 4096 on a GPU simulator; the
            default fits a 2-core CPU.
        total_steps: environment steps (robot control steps) to train for.
        seed: seeds the env, torch and minibatch order.
        save_interval: iterations between checkpoints.
        keep_checkpoints: how many iteration checkpoints to keep (plus `last.pt`).
        logger: where metrics go besides metrics.csv: `none`, or some of `wandb` (offline
            when no account is configured) and `tensorboard`, separated by commas.
        project: the wandb project (default: WANDB_PROJECT, else `mademos`).
        device: `auto` (GPU when present), `cpu` or `cuda`.
        torch_threads: CPU threads for the networks (0: automatic: one for minibatches of
            fewer than `SMALL_MINIBATCH` samples, else torch's default; see
            `small_batch_threads`).
        rollout_threads: CPU threads for the networks while collecting (0: as
            `torch_threads`). One step of a few hundred robots is too small to share between
            threads, and on a small CPU a second torch thread waiting for work holds a core
            that MuJoCo's threads need (docs/BENCHMARKS.md measures it).
        precision: the networks' matrix products: `float32`, `bfloat16` (parameters, losses
            and the optimizer stay float32) or `auto`: bfloat16 where the hardware has it (a
            GPU with bfloat16, a CPU with AMX or AVX512-BF16), float32 elsewhere.
        compile: compute the PPO losses with their backward, each rollout step's policy pass
            and the critic's pass over the rollout with torch.compile, in runs of at least
            `COMPILE_MIN_ITERATIONS` iterations (compiling takes about 15 s once, which shorter
            runs do not earn back); falls back to eager PyTorch if compiling fails.
        progress: show a progress bar.
    """

    num_envs: int = TRAIN_ROBOTS
    total_steps: int = TRAIN_STEPS
    seed: int = 0
    save_interval: int = 50
    keep_checkpoints: int = 3
    logger: str = "none"
    project: str | None = None
    device: str = "auto"
    torch_threads: int = 0
    rollout_threads: int = 1
    precision: str = "auto"
    compile: bool = True
    progress: bool = True

    def __post_init__(self):
        if self.num_envs < 1 or self.total_steps < 1:
            raise ValueError("num_envs and total_steps must be at least 1")
        if self.save_interval < 1 or self.keep_checkpoints < 1:
            raise ValueError("save_interval and keep_checkpoints must be at least 1")
        if self.torch_threads < 0 or self.rollout_threads < 0:
            raise ValueError("torch_threads and rollout_threads must be at least 0")
        unknown = [name for name in self.logger.split(",") if name not in LOGGERS]
        if unknown:
            raise ValueError(
                f"logger takes some of {', '.join(LOGGERS)} separated by commas, got "
                f"'{self.logger}'"
            )
        if self.device not in ("auto", "cpu", "cuda"):
            raise ValueError(f"device must be auto, cpu or cuda, got '{self.device}'")
        if self.precision not in PRECISIONS:
            raise ValueError(f"precision must be one of {PRECISIONS}, got '{self.precision}'")


# samples per minibatch below which one torch thread is as fast as several alone and far
# faster beside other work (docs/BENCHMARKS.md, "torch's threads beside other work")
SMALL_MINIBATCH = 1024


def small_batch_threads(config: TrainConfig) -> int:
    """`runner.torch_threads: 0`'s choice: 1 for a small minibatch, else 0 (torch's default)."""
    ppo = config.ppo
    minibatch = ppo.steps_per_env * config.runner.num_envs // ppo.minibatches
    return 1 if minibatch < SMALL_MINIBATCH else 0


@dataclass
class RunRecord:
    """What trained a run, written when it starts (not a setting).

    Attributes:
        mademos_version: the installed package's version.
        git_commit: the commit of the checkout mademos ran from, with `-dirty` when it had
            uncommitted changes; None outside a git checkout.
    """

    mademos_version: str = ""
    git_commit: str | None = None

    @classmethod
    def now(cls) -> RunRecord:
        return cls(metadata.version("mademos"), git_commit())


def git_commit() -> str | None:
    """HEAD of the git checkout this file is in (`-dirty` with uncommitted changes), or None."""
    folder = str(Path(__file__).resolve().parent)

    def git(*args: str) -> str:
        done = subprocess.run(
            ["git", "-C", folder, *args], capture_output=True, text=True, timeout=10, check=True
        )
        return done.stdout.strip()

    try:
        commit = git("rev-parse", "HEAD")
        dirty = git("status", "--porcelain", "--untracked-files=no")
    except (OSError, subprocess.SubprocessError):
        return None
    return f"{commit}-dirty" if dirty else commit


@dataclass
class InitConfig:
    """Starting from another run's policy (the paper's "starting point for new tasks").

    Attributes:
        from_run: the run directory whose policy (networks and normalizers) this run starts
            from; None: from scratch. The runs' algorithm, robot and observations must match.
        checkpoint: its checkpoint: `last`, `decoupled` or an iteration.
        freeze: branches whose policies do not change (their networks, their motors' std,
            their DEMOS mask rows and the statistics of the observations they read).
        reinit: branches whose policies start afresh.
        reinit_std: the action std of the re-initialized branches' motors at the start; None:
            the policy's initial std (`ppo.init_std`). Exploration noise that large breaks a
            grip at once (holding the box, arm noise of std 0.2 drops most boxes within 2 s,
            0.5 within 3 steps), so a new arm policy for a held object starts from a small one.
    """

    from_run: str | None = None
    checkpoint: str = "last"
    freeze: list[str] = field(default_factory=list)
    reinit: list[str] = field(default_factory=list)
    reinit_std: float | None = None

    def __post_init__(self):
        if (self.freeze or self.reinit) and self.from_run is None:
            raise ValueError("init.freeze and init.reinit need init.from_run")
        if self.reinit_std is not None and (not self.reinit or self.reinit_std <= 0):
            raise ValueError("init.reinit_std must be positive and needs init.reinit")
        both = sorted(set(self.freeze) & set(self.reinit))
        if both:
            raise ValueError(f"a branch cannot be both frozen and reinitialized: {both}")


@dataclass
class TrainConfig:
    """Everything a run needs; saved as config.yaml in the run directory.

    Attributes:
        algo: demos, ppo or mappo.
        env_name: the registered env (or env YAML file) `env` was resolved from.
        env: the env's whole config, resolved once (robot, terrain, rewards, gait,
            randomization, commands).
        actor_hidden: actor MLP sizes; None takes the algorithm's (`algos.registry`: ppo
            [512, 256, 128]; demos and mappo [256, 128, 64] per branch).
        critic_hidden: the centralized critic's MLP sizes.
        demos: DEMOS's own settings (lambda, p, eta, decouple_at): a DemosConfig for a demos
            run (the paper's values by default), None for any other algorithm, which refuses
            them.
        init: start from another run's policy, with branches frozen or afresh.
        record: what trained the run.
    """

    algo: str = DEFAULT_ALGO
    env_name: str = DEFAULT_ENV
    env: EnvConfig = field(default_factory=EnvConfig)
    runner: RunnerConfig = field(default_factory=RunnerConfig)
    ppo: PPOConfig = field(default_factory=PPOConfig)
    actor_hidden: list[int] | None = None
    critic_hidden: list[int] = field(default_factory=lambda: [512, 256, 128])
    demos: DemosConfig | None = None
    init: InitConfig = field(default_factory=InitConfig)
    record: RunRecord = field(default_factory=RunRecord)

    def __post_init__(self):
        if self.algo not in ALGORITHMS:
            raise ValueError(
                f"unknown algorithm '{self.algo}'; choose one of {', '.join(ALGORITHMS)}"
            )
        if self.actor_hidden is None:
            self.actor_hidden = list(ALGORITHMS[self.algo].actor_hidden)
        for name, sizes in (
            ("actor_hidden", self.actor_hidden),
            ("critic_hidden", self.critic_hidden),
        ):
            if not sizes or min(sizes) < 1:
                raise ValueError(f"{name} must be a non-empty list of positive sizes, got {sizes}")
        settings = ALGORITHMS[self.algo].settings
        if settings is None and self.demos is not None:
            raise ValueError(
                f"demos.* are DEMOS's settings (weight, p, threshold, decouple_at); a "
                f"{self.algo} run has no use for them (train with --algo demos)"
            )
        if settings is not None and self.demos is None:
            self.demos = settings()
        samples = self.runner.num_envs * self.ppo.steps_per_env
        if self.ppo.minibatches > samples:
            raise ValueError(
                f"ppo.minibatches {self.ppo.minibatches} is more than the rollout's {samples} "
                f"samples (runner.num_envs {self.runner.num_envs} x ppo.steps_per_env "
                f"{self.ppo.steps_per_env}): every minibatch would be empty"
            )


def resolve(
    algo: str | None = None,
    env: str | None = None,
    config_path: str | Path | None = None,
    flags: dict[str, Any] | None = None,
    assignments: dict[str, Any] | None = None,
) -> TrainConfig:
    """The training config for `algo` on the registered env `env` with every override
    applied and checked. A `--config` file may name both (`algo`, `env_name`); otherwise they
    default to demos on humanoid_terrain."""
    given = load_yaml(Path(config_path)) if config_path is not None else {}
    algo = algo or given.get("algo") or DEFAULT_ALGO
    env = env or given.get("env_name") or DEFAULT_ENV
    algorithm(algo)  # a clear error before any file is read for it
    # the env file's training settings (what the env needs to learn) under everything given
    given = merge(training_defaults(env), given)
    data = overridden(merge(given, {"algo": algo, "env_name": env}), flags, assignments)
    data.pop("record", None)  # written by the run that starts from this config
    overrides = data.pop("env", None) or {}
    if not isinstance(overrides, Mapping):
        raise ConfigError(
            f"config.env: expected a mapping of env settings (the env's name is env_name), "
            f"got {overrides!r}"
        )
    refuse_settings_in_absent_parts(to_dict(env_config(env)), assignments or {}, env)
    data["env"] = env_config(env, dict(overrides))
    return build(TrainConfig, data, where="config")


def resumed(
    recorded: TrainConfig,
    flags: dict[str, Any] | None = None,
    assignments: dict[str, Any] | None = None,
) -> TrainConfig:
    """The config of a run that resumes: its recorded one (`from_record`) with the flags and
    `--set` values applied as a new run's are, and every value checked again."""
    kept = to_dict(recorded)
    refuse_settings_in_absent_parts(kept["env"], assignments or {}, kept["env_name"])
    return build(TrainConfig, overridden(kept, flags, assignments), where="config")


def refuse_settings_in_absent_parts(
    env: Mapping[str, Any], assignments: Mapping[str, Any], env_name: str
) -> None:
    """A `--set env.PART.KEY=V` where the env has no PART (its terrain, its held object: null)
    would switch the part on with every other value at its default: refused, naming the part.
    Setting the whole part (`env.terrain={}`) stays possible."""
    for key in assignments:
        parts = key.split(".")
        if parts[0] != "env":
            continue
        node: Any = env
        for depth, part in enumerate(parts[1:-1], start=2):
            if not isinstance(node, Mapping) or part not in node:
                break
            node = node[part]
            if node is None:
                absent = ".".join(parts[:depth])
                raise ConfigError(
                    f"--set {key}: {env_name} has no {parts[depth - 1]} ({absent} is null), so "
                    f"this would add one with every other value at its default; train an env "
                    f"that has one, or set the whole part ({absent}={{...}})"
                )


def overridden(
    data: Mapping[str, Any], flags: dict[str, Any] | None, assignments: dict[str, Any] | None
) -> dict[str, Any]:
    """Config data with the command line's flags (those given, not None) set, then its
    dotted `--set` assignments."""
    data = set_dotted(data, {k: v for k, v in (flags or {}).items() if v is not None})
    return set_dotted(data, assignments or {})


def from_record(data: Mapping[str, Any], where: str) -> TrainConfig:
    """The config a run recorded (its config.yaml or a checkpoint's `config`), upgraded from
    an earlier version's form where it is one (`old_records`)."""
    return build(TrainConfig, upgrade_config(data, where), where=where)
