"""Transfer of learned branch policies to new tasks (the paper's move-box, move-stick and
hold-cup): the run's own branches keep walking while model-based controllers drive the arms
that hold an object.

`compose` puts a run's policy and branch controllers together: the controllers' branches
are driven by the controllers alone, and every other branch by the run. For branch policies
that run apart (demos, mappo) the replaced branches' learned policies are dropped, so what
they added to other branches' motors is gone; for one network over everything (ppo) the
network keeps running on all observations and only the replaced motors are overridden. A motor
of a replaced branch takes the controllers' action only: what kept branches put on it is
dropped. For a decoupled DEMOS run whose replaced branches form subsets of their own, the kept
branches' actions are exactly what they were in the whole policy.
"""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from mademos.algos.registry import algorithm
from mademos.config import difference, to_dict
from mademos.defaults import EVAL_ROBOTS, EVAL_SEED
from mademos.envs.controllers import PostureController, grasp_controller
from mademos.envs.multiagent import BatchedMultiAgentEnv
from mademos.envs.registry import env_config, load_env_dict, registered
from mademos.errors import ConfigError
from mademos.loaded_run import LoadedRun, Observations, load_run
from mademos.training.atomic import atomic_open
from mademos.training.run_dir import RunDir
from mademos.workflows import progress
from mademos.workflows.evaluation import evaluate

TASK_SECTION = "held_object"


class ComposedPolicy:
    """A run's deterministic policy with some branches driven by controllers instead.

    Args:
        run: the loaded run.
        env: the multi-agent env it acts in (the run's robot and action mode).
        controllers: branch controllers (`envs.controllers`); no branch in two of them.

    Attributes:
        replaced: the branches the controllers drive.
        kept: the branches the run drives.
    """

    def __init__(
        self,
        run: LoadedRun,
        env: BatchedMultiAgentEnv,
        controllers: Sequence[PostureController],
    ):
        robot = env.env.robot
        driven = [agent for controller in controllers for agent in controller.agents]
        unknown = sorted(set(driven) - set(env.agents))
        if unknown:
            raise ConfigError(
                f"controllers drive branches the robot has not: {', '.join(unknown)}; "
                f"branches: {', '.join(env.agents)}"
            )
        if len(set(driven)) != len(driven):
            raise ConfigError(f"a branch is driven by two controllers: {driven}")
        self.run, self.controllers = run, list(controllers)
        self.replaced = [a for a in env.agents if a in driven]
        self.kept = [a for a in env.agents if a not in driven]
        self.agents = list(env.agents)
        self._global = env.action_mode == "global"
        # branch policies that run apart are dropped with their branch; one network keeps going
        self._drop_replaced = algorithm(run.config.algo).local_inputs
        replaced_motors = np.zeros(robot.num_motors, dtype=bool)
        for agent in self.replaced:
            replaced_motors[robot.motor_indices(agent)] = True
        self._own = {a: robot.motor_indices(a) for a in self.agents}
        # the entries of each agent's action that land on replaced motors
        self._overridden = {
            a: replaced_motors if self._global else replaced_motors[self._own[a]]
            for a in self.agents
        }

    def __call__(self, obs: Observations) -> dict[str, np.ndarray]:
        """{agent: [N, d_i]} (or one robot's {agent: [d_i]}) -> {agent: action}, in the env's
        action mode."""
        learned = self.run.policy(obs)
        actions = {}
        for agent in self.agents:
            action = np.array(learned[agent], dtype=np.float64)
            if self._drop_replaced and agent in self.replaced:
                action[:] = 0.0
            action[..., self._overridden[agent]] = 0.0
            actions[agent] = action
        for controller in self.controllers:
            for agent, own in controller(obs).items():
                if self._global:
                    actions[agent][..., self._own[agent]] += own
                else:
                    actions[agent] += own
        return actions


def task_overrides(task: str, run: LoadedRun) -> dict[str, Any]:
    """The env overrides that turn a run's env into task env `task`: the task's object, terrain
    and reward terms, with the changes the run made to its own registered env kept (say an
    `env.last_action`), so that the run's policy observes and acts as it trained.

    Args:
        task: a registered env with a held object (`humanoid_move_box`, ...), made for the
            run's robot.
    """
    tasks = [name for name in registered() if TASK_SECTION in load_env_dict(name)]
    if task not in tasks:
        raise ConfigError(f"unknown task '{task}'; tasks: {', '.join(tasks)}")
    robot, task_robot = run.config.env.robot, load_env_dict(task).get("robot")
    if task_robot != robot:
        raise ConfigError(
            f"task '{task}' is made for the robot '{task_robot}'; this run's robot is '{robot}'"
        )
    recorded = to_dict(run.config.env)
    try:
        own = difference(recorded, to_dict(env_config(run.config.env_name)))
    except ConfigError:  # an env file that is gone: the run's env as recorded
        own = {}
    return difference(to_dict(env_config(task, own)), recorded)


def transfer(
    run_dir: str | Path,
    task: str,
    checkpoint: str = "last",
    episodes: int = 1,
    num_envs: int = EVAL_ROBOTS,
    seed: int = EVAL_SEED,
    seconds: float | None = None,
) -> dict[str, Any]:
    """Evaluates a run on a task: its own branches walk, the task's grasp controller drives
    the arms that hold the object (`compose`), on the run's env with the task's object.

    Returns the evaluation (velocity, survival, return, object held and spilled rates, with
    95% confidence intervals) with the task, the run, the checkpoint, the replaced and kept
    branches, and the run's independent subsets; also written to the run's
    `transfer/TASK-CHECKPOINT.json`.
    """
    run = load_run(run_dir, checkpoint)
    overrides = task_overrides(task, run)
    replaced: list[str] = []

    def composed(env: BatchedMultiAgentEnv) -> ComposedPolicy:
        policy = composed_for_task(run, env)
        replaced.extend(policy.replaced)
        return policy

    with progress.labelled(f"{task} with {Path(run_dir).name} ({checkpoint})"):
        metrics = evaluate(
            run,
            num_envs=num_envs,
            seconds=seconds,
            seed=seed,
            episodes=episodes,
            make_policy=composed,
            **overrides,
        )
    result = {
        "task": task,
        "run": str(run_dir),
        "algo": run.config.algo,
        "checkpoint": checkpoint,
        "env": run.config.env_name,
        "num_envs": num_envs,
        "episodes": episodes,
        "seed": seed,
        "replaced": replaced,
        "kept": [a for a in run.observation_index if a not in replaced],
        "subsets": run.subsets,
        "replaced_apart": _apart(run.subsets, replaced),
        **metrics,
        **run.checkpoint,
    }
    path = RunDir(run_dir).transfer_path(task, checkpoint)
    path.parent.mkdir(exist_ok=True)
    with atomic_open(path) as handle:
        json.dump(result, handle, indent=2)
    return result


def composed_for_task(run: LoadedRun, env: BatchedMultiAgentEnv) -> ComposedPolicy:
    """The run's policy with the task env's grasp controller on the arms that hold its object."""
    return ComposedPolicy(run, env, [grasp_controller(env.env)])


def _apart(subsets: Sequence[Sequence[str]], replaced: Sequence[str]) -> bool:
    """Whether the replaced branches are whole independent subsets (nothing the kept
    branches used is lost by replacing them)."""
    chosen = set(replaced)
    return all(set(s) <= chosen or not set(s) & chosen for s in subsets)


def summary_rows(result: Mapping[str, Any]) -> list[tuple[str, str]]:
    """(label, value) lines for the CLI's table of a transfer result."""
    rows = [
        ("task", result["task"]),
        ("controllers drive", ", ".join(result["replaced"])),
        ("run drives", ", ".join(result["kept"])),
        ("replaced branches are whole subsets", "yes" if result["replaced_apart"] else "no"),
    ]
    for key, label in (
        ("forward_velocity", "forward velocity [m/s]"),
        ("survival_rate", "upright at the end"),
        ("object_held_rate", "object still held"),
        ("spill_rate", "spilled"),
        ("episode_return", "return"),
    ):
        if key in result:
            rows.append((label, f"{result[key]:.3f} ± {result[f'{key}_ci95']:.3f}"))
    return rows
