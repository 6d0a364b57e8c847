"""`LocomotionEnv`: N robots walking on a plane or terrain, with Gymnasium vector-env semantics.

`reset(seed)` -> (obs [N, D], info); `step(actions [N, n])` -> (obs, reward [N],
terminated [N], truncated [N], info). A robot whose episode ends is reset in the same step; its
last observation and privileged state are in `info["final_obs"]` / `info["final_state"]` (rows
of finished robots), so timeouts can be bootstrapped. Observations, rewards and terminations
are numpy, vectorized over robots; physics runs in C threads (`BatchedSim`).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, ClassVar

import gymnasium as gym
import numpy as np

from mademos.envs.builder import STUCK_PREFIX, TORQUE_PREFIX, add_plane, build_model
from mademos.envs.config import EnvConfig
from mademos.envs.curriculum import Curriculum
from mademos.envs.gait import ReferenceGait
from mademos.envs.observations import ObservationLayout, privileged_dim
from mademos.envs.rewards import Rewards, StepQuantities
from mademos.envs.sim import BatchedSim
from mademos.envs.terrain import Terrain
from mademos.errors import ConfigError
from mademos.robot import Robot

Index = np.ndarray | slice  # robots to work on: indices [K] or a slice
ALL = slice(None)


class LocomotionEnv:
    """A batch of robots following a velocity target.

    Attributes:
        robot: the `Robot`.
        model: the compiled `mujoco.MjModel` (variant 0).
        num_envs: N.
        substeps: physics steps per control step.
        dt: control period [s].
        layout: `ObservationLayout` (global and per-branch observation indices).
        state_dim: size of the privileged state.
        single_observation_space, single_action_space: one robot's spaces; action bounds are
            per motor: the joint range around the standing pose, in action units.
        observation_space, action_space: the batched spaces.
        reward_names: names of the computed reward terms (keys of info["reward_terms"]).
    """

    metadata: ClassVar[dict] = {"autoreset_mode": gym.vector.AutoresetMode.SAME_STEP}

    def __init__(
        self, config: EnvConfig, num_envs: int, seed: int | None = None, name: str = "terrain"
    ):
        if num_envs < 1:
            raise ConfigError(f"num_envs must be at least 1, got {num_envs}")
        self.config, self.num_envs, self.name = config, num_envs, name
        self.robot = Robot.resolve(config.robot, branches=config.branches, feet=config.feet)
        self.dt = config.dt
        self.substeps = config.sim.substeps
        self.max_episode_steps = round(config.episode_length_s / self.dt)
        self.rng = np.random.default_rng(seed)
        self.terrain = Terrain(config.terrain) if config.terrain is not None else None
        ground = self.terrain.add_to_spec if self.terrain is not None else add_plane
        self.model = build_model(self.robot, config.sim, ground)
        self._setup_model_views()
        self.sim = BatchedSim(
            self.model,
            num_envs,
            self.substeps,
            config.sim.nthread,
            num_variants=1 + config.domain_rand.variants,
        )
        self.layout = ObservationLayout(
            self.robot.motors, self.robot.branches, config.commands.random
        )
        self.state_dim = privileged_dim(self.layout.global_dim, len(self.robot.feet))
        self.gait = ReferenceGait(
            config.gait, self.robot.motors, self.default_pose, self.robot.feet
        )
        try:
            self.rewards = Rewards(config.rewards, self.lower, self.upper, self.dt)
        except ValueError as err:
            raise ConfigError(f"rewards.scales: {err}") from None
        self.reward_names = self.rewards.names
        self.curriculum = (
            Curriculum(self.terrain, num_envs, self.rng, config.terrain.init_level_max)
            if self.terrain is not None and config.curriculum
            else None
        )
        self._make_spaces()
        n = self.robot.num_motors
        self.actions = np.zeros((num_envs, n))
        self.last_actions = np.zeros((num_envs, n))
        self.episode_step = np.zeros(num_envs, dtype=np.int64)
        self.command = np.zeros((num_envs, 3))
        self.origins = np.zeros((num_envs, 3))
        self.obs_noise = np.zeros(n)  # motor_noise sigma per motor
        self.stuck_motors = np.zeros(n, dtype=bool)  # motor_stuck: which motors are held
        self.stuck_angle = np.zeros(n)  # ... and at which angle
        self.obs = np.zeros((num_envs, self.layout.global_dim), dtype=np.float32)
        self._randomized = False  # variants are drawn at the first reset (or a seeded one)
        self._no_levels = np.zeros(num_envs)  # terrain level in the state without a curriculum

    # -- set-up ------------------------------------------------------------------------------

    def _setup_model_views(self) -> None:
        robot, model = self.robot, self.model
        self.default_pose = robot.default_pose.copy()
        self.lower = np.array([robot.joints[m].lower for m in robot.motors])
        self.upper = np.array([robot.joints[m].upper for m in robot.motors])
        self.qpos_ids = np.array([model.jnt_qposadr[model.joint(m).id] for m in robot.motors])
        self.qvel_ids = np.array([model.jnt_dofadr[model.joint(m).id] for m in robot.motors])
        self.home_height = float(model.key_qpos[0, 2])
        names = [model.sensor(i).name for i in range(model.nsensor)]
        self.torque_sensors = np.array(
            [model.sensor_adr[names.index(f"{TORQUE_PREFIX}{m}")] for m in robot.motors],
            dtype=np.int64,
        )

        def sensor_index(link: str) -> int:
            return int(model.sensor_adr[names.index(f"contact_{link}")])

        self.foot_sensors = np.array([sensor_index(f) for f in robot.feet], dtype=np.int64)
        links_with_sensors = [n.removeprefix("contact_") for n in names if n.startswith("contact_")]
        term = self.config.termination

        def matching(patterns: list[str]) -> np.ndarray:
            links = [link for link in links_with_sensors if any(p in link for p in patterns)]
            return np.array([sensor_index(link) for link in links], dtype=np.int64)

        self.terminal_sensors = matching(term.contact_links or [robot.root])
        self.penalized_sensors = matching(term.penalized_links)

    def _make_spaces(self) -> None:
        scale = self.config.control.action_scale
        low = np.where(np.isfinite(self.lower), (self.lower - self.default_pose) / scale, -np.inf)
        high = np.where(np.isfinite(self.upper), (self.upper - self.default_pose) / scale, np.inf)
        self.action_low, self.action_high = low, high
        self.single_action_space = gym.spaces.Box(low.astype(np.float32), high.astype(np.float32))
        self.single_observation_space = gym.spaces.Box(
            -np.inf, np.inf, (self.layout.global_dim,), np.float32
        )
        self.single_state_space = gym.spaces.Box(-np.inf, np.inf, (self.state_dim,), np.float32)
        self.action_space = gym.vector.utils.batch_space(self.single_action_space, self.num_envs)
        self.observation_space = gym.vector.utils.batch_space(
            self.single_observation_space, self.num_envs
        )

    # -- Gymnasium vector API ----------------------------------------------------------------

    def reset(
        self, seed: int | None = None, options: dict | None = None
    ) -> tuple[np.ndarray, dict]:
        """Resets every robot. Returns (obs [N, D], info).

        `options={"terrain_level": L}` starts every robot on terrain row L (evaluation by
        difficulty); the curriculum moves them as usual afterwards."""
        level = (options or {}).get("terrain_level")
        if seed is not None:
            self.rng = np.random.default_rng(seed)
            if self.curriculum is not None:
                self.curriculum.reseed(self.rng)
        if level is not None:
            self._start_on_level(level)
        if seed is not None or not self._randomized:
            dr = self.config.domain_rand
            self.sim.randomize_variants(self.rng, dr.friction_range, dr.added_mass_range)
            self._randomized = True
        self.reset_robots(np.arange(self.num_envs))
        self.obs = self._observe()
        return self.obs.copy(), {}

    def step(
        self, actions: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict]:
        """Applies actions [N, n]; returns (obs [N, D], reward [N], terminated [N],
        truncated [N], info)."""
        actions = self._checked_actions(actions)
        self.last_actions[:] = self.actions
        np.minimum(np.maximum(actions, self.action_low), self.action_high, out=self.actions)
        targets = self.default_pose + self.config.control.action_scale * self.actions
        if self.stuck_motors.any():
            targets[:, self.stuck_motors] = self.stuck_angle[self.stuck_motors]
        diverged = self.sim.step(targets)
        if np.count_nonzero(diverged):
            self.reset_robots(np.flatnonzero(diverged))
        self.episode_step += 1
        self._maybe_push()
        self._maybe_resample_commands()
        quantities = self._quantities()
        reward, terms = self.rewards.compute(quantities)
        fell = self._fallen(quantities)
        terminated = fell & ~diverged
        truncated = (self.episode_step >= self.max_episode_steps) | diverged
        done = terminated | truncated
        info: dict[str, Any] = {
            "reward_terms": terms,
            "forward_velocity": quantities.lin_vel[:, 0],
            "target_velocity": quantities.command[:, 0].copy(),
            "fell": fell,
            "diverged": diverged,
            "episode_length": self.episode_step.copy(),
        }
        obs = self.obs = self._observe(quantities)
        if np.count_nonzero(done):
            ids = np.flatnonzero(done)
            info["final_obs"] = obs[ids].copy()
            info["final_state"] = self.state(ids)
            info["done_ids"] = ids
            if self.curriculum is not None:
                self.curriculum.update(
                    ids, self._walked(ids), self.command[ids, 0] * self.config.episode_length_s
                )
            self.reset_robots(ids)
            obs[ids] = self._observe(ids=ids)
        if self.curriculum is not None:
            info["terrain_level"] = self.curriculum.levels.astype(np.float64)
        return obs.copy(), reward, terminated, truncated, info

    def close(self) -> None:
        self.sim.close()

    # -- resets ------------------------------------------------------------------------------

    def _start_on_level(self, level: int) -> None:
        if self.curriculum is None:
            raise ValueError("terrain_level needs an env with a terrain curriculum")
        if not 0 <= level <= self.curriculum.max_level:
            raise ValueError(
                f"terrain_level must be in 0..{self.curriculum.max_level}, got {level}"
            )
        self.curriculum.levels[:] = level

    def reset_robots(self, ids: np.ndarray) -> None:
        """Puts robots `ids` [K] back at the start of an episode: on their tile, standing,
        with a small random joint offset, a new command and (with DR) a new model variant."""
        ids = np.asarray(ids, dtype=np.int64)
        if len(ids) == 0:
            return
        self.sim.reset(ids)
        k = len(ids)
        if len(self.sim.variants) > 1:
            self.sim.assign_variants(ids, self.rng.integers(len(self.sim.variants), size=k))
        origins = np.zeros((k, 3))
        if self.curriculum is not None:
            origins = self.curriculum.origins(ids)
        elif self.terrain is not None:
            origins = self.terrain.origins[0, 0][None, :].repeat(k, axis=0)
        self.origins[ids] = origins
        qpos = self.sim.view("qpos", ids)
        spread = 0.0 if self.terrain is None else self.config.terrain.platform / 4
        qpos[:, :2] = origins[:, :2] + self.rng.uniform(-spread, spread, size=(k, 2))
        qpos[:, 2] = origins[:, 2] + self.home_height
        noise = self.config.domain_rand.init_joint_noise
        joints = self.default_pose + self.rng.uniform(
            -noise, noise, size=(k, self.robot.num_motors)
        )
        joints[:, self.stuck_motors] = self.stuck_angle[self.stuck_motors]  # starts held
        qpos[:, self.qpos_ids] = np.clip(joints, self.lower, self.upper)
        self.sim.state[ids, self.sim.slices["qpos"]] = qpos
        self.actions[ids] = 0.0
        self.last_actions[ids] = 0.0
        self.episode_step[ids] = 0
        self.command[ids] = self._sample_commands(k)

    def _sample_commands(self, k: int) -> np.ndarray:
        c = self.config.commands
        if not c.random:
            return np.tile([c.forward_velocity, 0.0, 0.0], (k, 1))
        return np.stack(
            [
                self.rng.uniform(*c.vx_range, k),
                self.rng.uniform(*c.vy_range, k),
                self.rng.uniform(*c.yaw_range, k),
            ],
            axis=1,
        )

    def _maybe_resample_commands(self) -> None:
        c = self.config.commands
        if not c.random:
            return
        interval = max(1, round(c.resample_s / self.dt))
        due = np.flatnonzero(self.episode_step % interval == 0)
        if len(due):
            self.command[due] = self._sample_commands(len(due))

    def _maybe_push(self) -> None:
        dr = self.config.domain_rand
        if dr.push_interval_s <= 0:
            return
        interval = max(1, round(dr.push_interval_s / self.dt))
        pushed = np.flatnonzero(self.episode_step % interval == 0)
        if len(pushed):
            qvel = self.sim.slices["qvel"]
            kick = self.rng.uniform(-dr.push_velocity, dr.push_velocity, size=(len(pushed), 2))
            self.sim.state[pushed, qvel.start : qvel.start + 2] += kick

    # -- per-step quantities -----------------------------------------------------------------

    def _base(self, ids: Index = ALL) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(position [K, 3], rotation base->world [K, 3, 3], lin vel [K, 3] and ang vel [K, 3]
        in the base frame) of robots `ids`."""
        qpos, qvel = self.sim.view("qpos", ids), self.sim.view("qvel", ids)
        rotation = quat_to_matrix(qpos[:, 3:7])
        lin_vel = np.matmul(qvel[:, None, 0:3], rotation)[:, 0]  # free joint: world linear
        return qpos[:, :3], rotation, lin_vel, qvel[:, 3:6]  # free joint: local angular

    def _joints(self, ids: Index = ALL) -> tuple[np.ndarray, np.ndarray]:
        return (
            self.sim.view("qpos", ids)[:, self.qpos_ids],
            self.sim.view("qvel", ids)[:, self.qvel_ids],
        )

    def _quantities(self) -> StepQuantities:
        _, rotation, lin_vel, ang_vel = self._base()
        q, qd = self._joints()
        sensors = self.sim.sensordata
        phase = self.gait.clock(self.episode_step * self.dt)
        return StepQuantities(
            lin_vel=lin_vel,
            ang_vel=ang_vel,
            gravity=-rotation[:, 2, :],
            q=q,
            qd=qd,
            torques=sensors[:, self.torque_sensors],  # applied in the last physics step
            actions=self.actions,
            last_actions=self.last_actions,
            contacts=sensors[:, self.foot_sensors] > 0,
            body_contacts=np.count_nonzero(sensors[:, self.penalized_sensors] > 0, axis=1),
            command=self.command,
            q_ref=self.gait.joint_targets(phase),
            stance_ref=self.gait.stance(phase),
            phase=phase,
        )

    def _fallen(self, s: StepQuantities) -> np.ndarray:
        term = self.config.termination
        tilted = s.gravity[:, 2] > -np.cos(term.max_tilt)
        low = self.base_height() < term.min_height
        touched = np.count_nonzero(self.sim.sensordata[:, self.terminal_sensors] > 0, axis=1) > 0
        return tilted | low | touched

    def base_height(self, ids: Index = ALL) -> np.ndarray:
        """Base height above the terrain under it [K] (m) of robots `ids`."""
        position = self.sim.view("qpos", ids)[:, :3]
        ground = self.terrain.height_at(position[:, :2]) if self.terrain is not None else 0.0
        return position[:, 2] - ground

    def _walked(self, ids: np.ndarray) -> np.ndarray:
        return np.linalg.norm(self.sim.view("qpos", ids)[:, :2] - self.origins[ids, :2], axis=1)

    def _observe(self, s: StepQuantities | None = None, ids: Index = ALL) -> np.ndarray:
        """Global observations [K, D] of robots `ids` (all, when computed from this step's
        quantities `s`), with the noise of motor_noise applied."""
        if s is None:
            _, rotation, _, _ = self._base(ids)
            gravity = -rotation[:, 2, :]
            phase = self.gait.clock(self.episode_step[ids] * self.dt)
            q, qd = self._joints(ids)
        else:
            gravity, phase, q, qd = s.gravity, s.phase, s.q, s.qd
        if self.obs_noise.any():
            q = q + self.rng.normal(size=q.shape) * self.obs_noise
            qd = qd + self.rng.normal(size=qd.shape) * self.obs_noise
        groups = {
            "gravity": gravity,
            "clock": ReferenceGait.clock_observation(phase),
            "joint_pos": q - self.default_pose,
            "joint_vel": qd * self.config.dof_vel_scale,
            "last_action": self.actions[ids],
        }
        if "command" in self.layout.slices:
            groups["command"] = self.command[ids]
        return self.layout.assemble(groups)

    def state(self, ids: Index = ALL) -> np.ndarray:
        """Privileged state [K, state_dim] float32 of robots `ids` for centralized critics: the
        global obs, base linear and angular velocity (base frame), height above terrain, foot
        contacts, command, terrain level."""
        _, _, lin_vel, ang_vel = self._base(ids)
        levels = self.curriculum.levels if self.curriculum is not None else self._no_levels
        contacts = (self.sim.sensordata[ids][:, self.foot_sensors] > 0).astype(np.float64)
        return np.concatenate(
            [
                self.obs[ids],
                lin_vel,
                ang_vel,
                self.base_height(ids)[:, None],
                contacts,
                self.command[ids],
                levels[ids, None],
            ],
            axis=1,
        ).astype(np.float32)

    # -- resume -------------------------------------------------------------------------------

    def state_dict(self) -> dict[str, Any]:
        """Everything that evolves while the env runs (physics, episode bookkeeping, variants,
        curriculum, malfunctions, random generator), so that a resumed run continues exactly."""
        variants = self.sim.variants
        state = {
            "sim_state": self.sim.state.copy(),
            "sensordata": self.sim.sensordata.copy(),
            "variant": self.sim.variant.copy(),
            "variant_friction": np.stack([v.geom_friction[:, 0] for v in variants]),
            "variant_mass": np.stack([v.body_mass.copy() for v in variants]),
            "actions": self.actions.copy(),
            "last_actions": self.last_actions.copy(),
            "episode_step": self.episode_step.copy(),
            "command": self.command.copy(),
            "origins": self.origins.copy(),
            "obs": self.obs.copy(),
            "obs_noise": self.obs_noise.copy(),
            "stuck_motors": self.stuck_motors.copy(),
            "stuck_angle": self.stuck_angle.copy(),
            "randomized": self._randomized,
            "rng": self.rng.bit_generator.state,
        }
        if self.curriculum is not None:
            state["levels"] = self.curriculum.levels.copy()  # its generator is self.rng
        return state

    def load_state_dict(self, state: dict[str, Any]) -> None:
        """Restores a `state_dict` taken from an env with the same config and num_envs."""
        if state["sim_state"].shape != self.sim.state.shape:
            raise ValueError(
                f"saved env state is for {state['sim_state'].shape[0]} robots with state size "
                f"{state['sim_state'].shape[1]}, this env has {self.sim.state.shape}"
            )
        if state["sensordata"].shape != self.sim.sensordata.shape:
            # the model's sensors changed (e.g. a state saved before torque sensors existed)
            raise ValueError(
                f"saved env state has {state['sensordata'].shape[1]} sensor values per robot, "
                f"this env's model has {self.sim.sensordata.shape[1]}"
            )
        self.sim.state[:] = state["sim_state"]
        self.sim.sensordata[:] = state["sensordata"]
        for variant, friction, mass in zip(
            self.sim.variants, state["variant_friction"], state["variant_mass"], strict=True
        ):
            variant.geom_friction[:, 0] = friction
            variant.body_mass[:] = mass
        self.sim.assign_variants(np.arange(self.num_envs), np.asarray(state["variant"]))
        for name in (
            "actions",
            "last_actions",
            "episode_step",
            "command",
            "origins",
            "obs",
            "obs_noise",
            "stuck_motors",
            "stuck_angle",
        ):
            getattr(self, name)[:] = state[name]
        for index in range(self.robot.num_motors):
            motor = f"{STUCK_PREFIX}{self.robot.motors[index]}"
            self.sim.set_equality(
                motor, bool(self.stuck_motors[index]), float(self.stuck_angle[index])
            )
        self._randomized = bool(state["randomized"])
        self.rng.bit_generator.state = state["rng"]
        if self.curriculum is not None:
            self.curriculum.levels[:] = state["levels"]

    # -- checks and malfunctions -------------------------------------------------------------

    def _checked_actions(self, actions: np.ndarray) -> np.ndarray:
        if isinstance(actions, Mapping):
            raise TypeError(
                "the batched env takes robot actions as one array of shape "
                f"{self.action_space.shape} (robots, motors), got a dict; agents' actions go "
                "to BatchedMultiAgentEnv"
            )
        actions = np.asarray(actions, dtype=np.float64)
        expected = (self.num_envs, self.robot.num_motors)
        if actions.shape != expected:
            raise ValueError(
                f"actions must have shape {expected} (robots, motors), got {actions.shape}"
            )
        if not np.isfinite(actions).all():
            robot, motor = np.argwhere(~np.isfinite(actions))[0]
            raise ValueError(
                "actions contain NaN or inf (first at robot "
                f"{robot}, motor '{self.robot.motors[motor]}')"
            )
        return actions

    def _motor(self, motor: str) -> int:
        if motor not in self.robot.motors:
            raise ValueError(f"unknown motor '{motor}'; motors: {', '.join(self.robot.motors)}")
        return self.robot.motors.index(motor)

    def motor_noise(self, motor: str, sigma: float) -> None:
        """Adds Gaussian noise (std `sigma`) to that motor's observed position and velocity."""
        if sigma < 0:
            raise ValueError(f"noise sigma must be non-negative, got {sigma}")
        self.obs_noise[self._motor(motor)] = sigma

    def motor_stuck(self, motor: str, angle: float) -> None:
        """Holds that joint at `angle` whatever the policy commands (for every robot)."""
        index = self._motor(motor)
        self.stuck_angle[index] = angle
        self.stuck_motors[index] = True
        self.sim.set_equality(f"{STUCK_PREFIX}{motor}", True, angle)

    def clear_malfunctions(self) -> None:
        """Removes all motor noise and frees all stuck motors."""
        self.obs_noise[:] = 0.0
        for index in np.flatnonzero(self.stuck_motors):
            self.sim.set_equality(f"{STUCK_PREFIX}{self.robot.motors[index]}", False)
        self.stuck_motors[:] = False


def _quat_to_matrix_operator() -> np.ndarray:
    """A [16, 9] matrix taking the outer product q q^T (flattened) to 2 x the non-identity
    part of the rotation matrix of q = (w, x, y, z): R = I + reshape(vec(q q^T) @ A)."""
    w, x, y, z = range(4)

    def pair(a: int, b: int) -> int:
        return 4 * a + b

    terms = {  # R[i][j] - I[i][j] as signed sums of 2 q_a q_b
        (0, 0): [(-1, y, y), (-1, z, z)],
        (0, 1): [(1, x, y), (-1, w, z)],
        (0, 2): [(1, x, z), (1, w, y)],
        (1, 0): [(1, x, y), (1, w, z)],
        (1, 1): [(-1, x, x), (-1, z, z)],
        (1, 2): [(1, y, z), (-1, w, x)],
        (2, 0): [(1, x, z), (-1, w, y)],
        (2, 1): [(1, y, z), (1, w, x)],
        (2, 2): [(-1, x, x), (-1, y, y)],
    }
    operator = np.zeros((16, 9))
    for (i, j), products in terms.items():
        for sign, a, b in products:
            operator[pair(a, b), 3 * i + j] += 2.0 * sign
    return operator


_QUAT_TO_MATRIX = _quat_to_matrix_operator()
_IDENTITY = np.eye(3).reshape(9)


def quat_to_matrix(quat: np.ndarray) -> np.ndarray:
    """Rotation matrices [N, 3, 3] of unit quaternions (w, x, y, z) [N, 4].

    One outer product and one matrix product for the whole batch, so that small batches (the
    single-robot PettingZoo env) pay few NumPy calls.
    """
    outer = (quat[:, :, None] * quat[:, None, :]).reshape(-1, 16)
    return (outer @ _QUAT_TO_MATRIX + _IDENTITY).reshape(-1, 3, 3)
