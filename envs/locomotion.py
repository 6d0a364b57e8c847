"""`LocomotionEnv`: N robots walking on a plane or terrain, with Gymnasium vector-env semantics.

`reset(seed)` -> (obs [N, D], info); `step(actions [N, n])` -> (obs, reward [N],
terminated [N], truncated [N], info: `StepInfo`). It is a `gymnasium.vector.VectorEnv` in
same-step autoreset mode: a robot whose episode ends is reset in the same step, its last
observation in `info["final_obs"]` (an object array [N], Gymnasium's convention, with the mask
`info["_final_obs"]`) and its last privileged state in `info["final_state"]` (rows of the
finished robots `info["done_ids"]`), so timeouts can be bootstrapped. Physics runs in C
threads (`BatchedSim`); observations, rewards and terminations are NumPy code vectorized over
robots, which is also the specification of the compiled kernel (`compiled_task`) that computes
them in one call for every env without a held object.

The env is composed of parts, each with its own state: `Kinematics` (reading the base and
joints), `Commands`, `Randomization`, `Malfunctions`, the terrain `Curriculum`, and in the
transfer tasks a `HeldObject`; the env's own is the episode bookkeeping (`EpisodeState`). Its
`state_dict` is theirs together (`saved_state.SavedState`); Gymnasium's per-sub-env hooks are
`vector_hooks.SharedEnvHooks`, and breaking motors is `malfunctions.BreakableMotors`.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from typing import Any, ClassVar

import gymnasium as gym
import numpy as np

from mademos.envs import compiled_task
from mademos.envs.builder import TORQUE_PREFIX, add_plane, build_model
from mademos.envs.commands import Commands
from mademos.envs.config import EnvConfig
from mademos.envs.curriculum import Curriculum
from mademos.envs.gait import ReferenceGait
from mademos.envs.held_object import HeldObject, ObjectInHands, ObjectQuantities
from mademos.envs.kinematics import ALL, Index, Kinematics, projected_gravity
from mademos.envs.malfunctions import BreakableMotors, Malfunctions
from mademos.envs.observations import ObservationLayout, privileged_dim
from mademos.envs.randomization import Randomization
from mademos.envs.rendering import RobotCamera
from mademos.envs.rewards import Rewards, StepQuantities
from mademos.envs.saved_state import SavedState
from mademos.envs.sim import BatchedSim
from mademos.envs.step_info import StepInfo
from mademos.envs.terrain import Terrain, with_room_to_walk
from mademos.envs.vector_hooks import SharedEnvHooks
from mademos.errors import ConfigError
from mademos.robot import Robot


@dataclasses.dataclass
class EpisodeState:
    """The env's own per-robot bookkeeping (N robots, n motors, D observation). Every field is
    saved for resume: a new field cannot be left out of it.

    Attributes:
        actions: [N, n] the actions applied in the last step (clipped to the action space).
        last_actions: [N, n] the step before's.
        own_actions: [N, n] each motor's branch's own output in the last step, as the
            multi-agent view reported it (`last_action: own`).
        episode_step: [N] control steps since each robot's reset.
        reset_next: [N] bool, in next-step autoreset mode: the episode ended in the last
            step, so the next one resets the robot.
        origins: [N, 3] where each robot started its episode.
        obs: [N, D] the last observations.
    """

    actions: np.ndarray
    last_actions: np.ndarray
    own_actions: np.ndarray
    episode_step: np.ndarray
    reset_next: np.ndarray
    origins: np.ndarray
    obs: np.ndarray

    @classmethod
    def zeros(cls, num_envs: int, num_motors: int, obs_dim: int) -> EpisodeState:
        return cls(
            actions=np.zeros((num_envs, num_motors)),
            last_actions=np.zeros((num_envs, num_motors)),
            own_actions=np.zeros((num_envs, num_motors)),
            episode_step=np.zeros(num_envs, dtype=np.int64),
            reset_next=np.zeros(num_envs, dtype=bool),
            origins=np.zeros((num_envs, 3)),
            obs=np.zeros((num_envs, obs_dim), dtype=np.float32),
        )

    def state_dict(self) -> dict[str, np.ndarray]:
        return {f.name: getattr(self, f.name).copy() for f in dataclasses.fields(self)}

    def load_state_dict(self, state: dict[str, np.ndarray]) -> None:
        for f in dataclasses.fields(self):
            getattr(self, f.name)[:] = state[f.name]


class LocomotionEnv(SharedEnvHooks, SavedState, BreakableMotors, gym.vector.VectorEnv):
    """A batch of robots following a velocity target.

    Attributes:
        robot: the `Robot`.
        model: the compiled `mujoco.MjModel` (variant 0).
        num_envs: N.
        substeps: physics steps per control step.
        dt: control period [s].
        layout: `ObservationLayout` (global and per-branch observation indices).
        state_dim: size of the privileged state.
        default_pose: [n] the standing pose; observed joint positions are relative to it.
        action_offset: [n] the PD targets of a zero action (target = action_offset +
            action_scale * action): the standing pose, with the holding arms in their grasp
            posture in a held-object task.
        single_observation_space, single_action_space: one robot's spaces; action bounds are
            per motor: the joint range around `action_offset`, in action units.
        observation_space, action_space: the batched spaces.
        reward_names: names of the computed reward terms (keys of info["reward_terms"]).
        render_mode: None or `rgb_array` (`render()` gives one frame per robot).
        autoreset_mode: Gymnasium's `SAME_STEP` (the default: a finished robot is reset in
            the step that ends its episode, its last observation in `final_obs`) or
            `NEXT_STEP` (the step returns the last observation and the next one resets it,
            ignoring its action; what Gymnasium's observation wrappers need).
    """

    metadata: ClassVar[dict] = {
        "autoreset_mode": gym.vector.AutoresetMode.SAME_STEP,
        "render_modes": ["rgb_array"],
    }

    def __init__(
        self,
        config: EnvConfig,
        num_envs: int,
        seed: int | None = None,
        name: str = "terrain",
        render_mode: str | None = None,
        autoreset_mode: gym.vector.AutoresetMode | str = gym.vector.AutoresetMode.SAME_STEP,
    ):
        if num_envs < 1:
            raise ConfigError(f"num_envs must be at least 1, got {num_envs}")
        if render_mode not in (None, "rgb_array"):
            raise ConfigError(f"render_mode must be None or 'rgb_array', got '{render_mode}'")
        self.config, self.num_envs, self.name = config, num_envs, name
        self.render_mode = render_mode
        self._set_autoreset_mode(autoreset_mode)
        self.robot = Robot.resolve(
            config.robot,
            branches=config.branches,
            feet=config.feet,
            default_angles=config.default_angles,
            base_height=config.base_height,
        )
        self.dt = config.dt
        self.substeps = config.sim.substeps
        self.max_episode_steps = round(config.episode_length_s / self.dt)
        self.rng = np.random.default_rng(seed)
        self.terrain = None
        if config.terrain is not None:
            # robots overshoot their command: room for a quarter more than it asks
            reach = 1.25 * config.commands.top_speed * config.episode_length_s
            self.terrain = Terrain(with_room_to_walk(config.terrain, reach))
        ground = self.terrain.add_to_spec if self.terrain is not None else add_plane
        held = config.held_object
        scene = ObjectInHands(held, self.robot) if held is not None else None
        # a camera draws the URDF's visual meshes; the physics is the same either way
        sim = (
            config.sim
            if render_mode is None
            else dataclasses.replace(config.sim, visual_meshes=True)
        )
        self.model = build_model(self.robot, sim, ground, extra=scene)
        self._setup_model_views()
        self.posture = scene.posture if scene is not None else {}
        self.start_pose = self.default_pose.copy()
        for motor, angle in self.posture.items():
            self.start_pose[self.robot.motors.index(motor)] = angle
        # A zero action holds the pose an episode starts in, so that a new policy for the
        # holding arms (fine-tuning with them re-initialized) keeps the grasp from its first
        # step; observations stay relative to the standing pose, as the walking env's are.
        self.action_offset = self.start_pose
        self._make_parts(num_envs)
        self._make_task()
        self.curriculum = (
            Curriculum(self.terrain, num_envs, self.rng, config.terrain.init_level_max)
            if self.terrain is not None and config.curriculum
            else None
        )
        self._make_spaces()
        self.episode = EpisodeState.zeros(num_envs, self.robot.num_motors, self.layout.global_dim)
        for malfunction in config.malfunctions:
            self._break(malfunction)
        self._no_levels = np.zeros(num_envs)  # terrain level in the state without a curriculum
        self._flat_ground = np.zeros(num_envs)
        self._no_noise = np.zeros((num_envs, self.robot.num_motors))
        self._compiled = compiled_task.CompiledTask(self) if compiled_task.supports(self) else None
        self._camera = RobotCamera(self.model)

    # -- set-up ------------------------------------------------------------------------------

    def _set_autoreset_mode(self, autoreset_mode: gym.vector.AutoresetMode | str) -> None:
        """Same-step (the default) or next-step autoreset, as Gymnasium names them."""
        modes = (gym.vector.AutoresetMode.SAME_STEP, gym.vector.AutoresetMode.NEXT_STEP)
        mode = gym.vector.AutoresetMode(autoreset_mode)
        if mode not in modes:
            raise ConfigError(f"autoreset_mode must be SAME_STEP or NEXT_STEP, got {mode}")
        self.metadata = {**self.metadata, "autoreset_mode": mode}
        self._next_step = mode == gym.vector.AutoresetMode.NEXT_STEP

    def _make_parts(self, num_envs: int) -> None:
        """The batched physics and the parts that hold state of their own."""
        config = self.config
        self.sim = BatchedSim(
            self.model,
            num_envs,
            self.substeps,
            config.sim.nthread,
            num_variants=1 + config.domain_rand.variants,
        )
        self.kinematics = Kinematics(self.robot, self.model, self.sim)
        self.commands = Commands(config.commands, num_envs, self.dt)
        self.randomization = Randomization(config.domain_rand, self.sim, self.dt)
        self.malfunctions = Malfunctions(self.robot.motors, self.sim)
        self.held_object = (
            HeldObject(config.held_object, self.model, self.sim, self.dt)
            if config.held_object is not None
            else None
        )

    def _make_task(self) -> None:
        """The observation layout, the privileged state, the reference gait and the rewards."""
        config = self.config
        self.layout = ObservationLayout(
            self.robot.motors,
            self.robot.branches,
            config.commands.random,
            last_action=config.last_action != "none",
        )
        if config.last_action == "own" and self.robot.shared_motors():
            raise ConfigError(
                "last_action: own needs branches that share no motor; shared: "
                + ", ".join(self.robot.shared_motors())
            )
        self._own_reported = False
        self.state_dim = privileged_dim(self.layout.global_dim, len(self.robot.feet))
        # the arms holding an object are meant to hold their grasp posture, not swing
        held_gait = dataclasses.replace(
            config.gait,
            joints={m: g for m, g in config.gait.joints.items() if m not in self.posture},
        )
        self.gait = ReferenceGait(held_gait, self.robot.motors, self.start_pose, self.robot.feet)
        try:
            self.rewards = Rewards(
                config.rewards, self.lower, self.upper, self.dt, self.held_object is not None
            )
        except ValueError as err:
            raise ConfigError(f"rewards.scales: {err}") from None
        self.reward_names = self.rewards.names

    def _setup_model_views(self) -> None:
        robot, model = self.robot, self.model
        self.default_pose = robot.default_pose.copy()
        self.lower = np.array([robot.joints[m].lower for m in robot.motors])
        self.upper = np.array([robot.joints[m].upper for m in robot.motors])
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
        offset = self.action_offset
        low = np.where(np.isfinite(self.lower), (self.lower - offset) / scale, -np.inf)
        high = np.where(np.isfinite(self.upper), (self.upper - offset) / scale, np.inf)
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
        if seed is not None or not self.randomization.drawn:
            self.randomization.draw_variants(self.rng)
        self.reset_robots(np.arange(self.num_envs))
        self.episode.obs[:] = self._observe()
        return self.episode.obs.copy(), {}

    def step(
        self, actions: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, StepInfo]:
        """Applies actions [N, n]; returns (obs [N, D], reward [N], terminated [N],
        truncated [N], info)."""
        actions = self._checked_actions(actions)
        if self.config.last_action == "own" and not self._own_reported:
            raise RuntimeError(
                "this env observes each branch's own last output (last_action: own): step "
                "it through its multi-agent view (BatchedMultiAgentEnv, the PettingZoo "
                "env), which reports them"
            )
        episode = self.episode
        targets = self._take_actions(actions)
        self._own_reported = False
        if self.held_object is not None:
            self.held_object.before_step()
        diverged = self.sim.step(targets)
        held = self._hold_object(diverged)
        if np.count_nonzero(diverged):
            self.reset_robots(np.flatnonzero(diverged))
        episode.episode_step += 1
        self.randomization.push_due(episode.episode_step, self.rng)
        self.commands.resample_due(episode.episode_step, self.rng)
        if self._compiled is not None:
            reward, terms, fell, forward_velocity = self._compiled_task()
        else:
            quantities = self._quantities(held)
            reward, terms = self.rewards.compute(quantities)
            fell = self._fallen(quantities)
            forward_velocity = quantities.lin_vel[:, 0]
            episode.obs[:] = self._observe(quantities)
        terminated = fell & ~diverged
        truncated = (episode.episode_step >= self.max_episode_steps) | diverged
        if self._next_step:  # robots whose episode ended last step start a new one now
            starting = episode.reset_next.copy()
            terminated &= ~starting
            truncated &= ~starting
        done = terminated | truncated
        info = self._step_info(terms, forward_velocity, fell, diverged, held)
        obs = episode.obs
        if np.count_nonzero(done):
            ids = np.flatnonzero(done)
            if not self._next_step:
                final = np.full(self.num_envs, None, dtype=object)
                final[ids] = list(obs[ids])  # rows of a copy: the resets below overwrite obs
                info["final_obs"], info["_final_obs"] = final, done.copy()
            info["final_state"] = self.state(ids)
            info["done_ids"] = ids
            if self.curriculum is not None:
                commanded = self.commands.values[ids, 0] * self.config.episode_length_s
                self.curriculum.update(ids, self._walked(ids), commanded)
            if not self._next_step:
                self.restart(ids)
        if self._next_step:
            if np.count_nonzero(starting):  # their actions are ignored: a new episode starts
                ids = np.flatnonzero(starting)
                self.restart(ids)
                reward[ids] = 0.0
            episode.reset_next[:] = done
        if self.curriculum is not None:
            info["terrain_level"] = self.curriculum.levels.astype(np.float64)
        return obs.copy(), reward, terminated, truncated, info

    def _step_info(
        self,
        terms: dict[str, np.ndarray],
        forward_velocity: np.ndarray,
        fell: np.ndarray,
        diverged: np.ndarray,
        held: ObjectQuantities | None,
    ) -> StepInfo:
        """This step's info, before the resets of robots whose episode ended."""
        info = StepInfo(
            reward_terms=terms,
            forward_velocity=forward_velocity,
            target_velocity=self.commands.values[:, 0].copy(),
            fell=fell,
            diverged=diverged,
            episode_length=self.episode.episode_step.copy(),
        )
        if held is not None:
            info.update(
                object_held=held.held,
                dropped=~held.held,
                spilled=held.spilled,
                object_tilt=held.tilt,
                object_offset=held.offset,
                grip_force=held.force,
            )
        if np.count_nonzero(fell):  # from the state the robots fell in
            info["fall_causes"] = self.fall_causes()
        return info

    def render(self) -> tuple[np.ndarray, ...] | None:
        """One RGB frame [H, W, 3] uint8 per robot, each from a camera following it (in
        `rgb_array` mode; None otherwise)."""
        if self.render_mode is None:
            return None
        return tuple(self._camera.frame(state) for state in self.sim.state)

    def close(self, **kwargs: Any) -> None:
        if self.closed:
            return
        self._camera.close()
        self.sim.close()
        self.closed = True

    # -- resets ------------------------------------------------------------------------------

    def _start_on_level(self, level: int) -> None:
        if self.curriculum is None:
            raise ValueError("terrain_level needs an env with a terrain curriculum")
        if not 0 <= level <= self.curriculum.max_level:
            raise ValueError(
                f"terrain_level must be in 0..{self.curriculum.max_level}, got {level}"
            )
        self.curriculum.levels[:] = level

    def restart(self, ids: np.ndarray) -> None:
        """Starts a new episode for robots `ids` [K] now, their observations in `episode.obs`
        (the autoreset's resets, and a caller's partial reset as TorchRL asks for)."""
        ids = np.asarray(ids, dtype=np.int64)
        self.reset_robots(ids)
        self.episode.obs[ids] = self._observe(ids=ids)

    def reset_robots(self, ids: np.ndarray) -> None:
        """Puts robots `ids` [K] back at the start of an episode: on their tile, standing,
        with a small random joint offset, a new command and (with DR) a new model variant."""
        ids = np.asarray(ids, dtype=np.int64)
        if len(ids) == 0:
            return
        self.sim.reset(ids)
        k = len(ids)
        self.randomization.reset(ids, self.rng)
        origins = np.zeros((k, 3))
        if self.curriculum is not None:
            origins = self.curriculum.origins(ids)
        elif self.terrain is not None:
            origins = self.terrain.origins[0, 0][None, :].repeat(k, axis=0)
        self.episode.origins[ids] = origins
        qpos = self.sim.view("qpos", ids)
        spread = 0.0 if self.terrain is None else self.config.terrain.platform / 4
        qpos[:, :2] = origins[:, :2] + self.rng.uniform(-spread, spread, size=(k, 2))
        qpos[:, 2] = origins[:, 2] + self.home_height
        joints = self.randomization.initial_joints(self.start_pose, k, self.rng)
        joints = self.malfunctions.held_targets(joints)  # a stuck motor starts held
        qpos[:, self.kinematics.qpos_ids] = np.clip(joints, self.lower, self.upper)
        self.sim.state[ids, self.sim.slices["qpos"]] = qpos
        if self.held_object is not None:
            self.held_object.reset(ids)
        self.episode.actions[ids] = 0.0
        self.episode.last_actions[ids] = 0.0
        self.episode.own_actions[ids] = 0.0
        self.episode.episode_step[ids] = 0
        self.episode.reset_next[ids] = False
        self.commands.reset(ids, self.rng)

    # -- per-step quantities -----------------------------------------------------------------

    def _hold_object(self, diverged: np.ndarray) -> ObjectQuantities | None:
        """The carried object after the physics step (the grip of diverged robots, about to be
        reset, does not give)."""
        if self.held_object is None:
            return None
        position, rotation, _, _ = self.kinematics.base()
        return self.held_object.after_step(position, rotation, ignore=diverged)

    def _quantities(self, held: ObjectQuantities | None = None) -> StepQuantities:
        _, rotation, lin_vel, ang_vel = self.kinematics.base()
        q, qd = self.kinematics.joints()
        sensors = self.sim.sensordata
        episode = self.episode
        phase = self.gait.clock(episode.episode_step * self.dt)
        return StepQuantities(
            lin_vel=lin_vel,
            ang_vel=ang_vel,
            gravity=projected_gravity(rotation),
            q=q,
            qd=qd,
            torques=sensors[:, self.torque_sensors],  # applied in the last physics step
            actions=episode.actions,
            last_actions=episode.last_actions,
            contacts=sensors[:, self.foot_sensors] > 0,
            body_contacts=np.count_nonzero(sensors[:, self.penalized_sensors] > 0, axis=1),
            command=self.commands.values,
            q_ref=self.gait.joint_targets(phase),
            stance_ref=self.gait.stance(phase),
            phase=phase,
            held_object=held,
        )

    def _compiled_task(self) -> tuple[np.ndarray, dict[str, np.ndarray], np.ndarray, np.ndarray]:
        """This step's reward [N], weighted terms {name: [N]}, falls [N] and forward velocity
        [N] from the compiled kernel, which also writes the observations into `episode.obs`."""
        episode = self.episode
        noise = self.malfunctions.sensor_noise(self.num_envs, self.rng)
        q_noise, qd_noise = (self._no_noise, self._no_noise) if noise is None else noise
        observed = episode.own_actions if self.config.last_action == "own" else episode.actions
        reward, terms, fell, forward = self._compiled.evaluate(
            self.sim.state,
            self.sim.sensordata,
            episode.actions,
            episode.last_actions,
            observed,
            episode.episode_step,
            self.commands.values,
            self.ground_height(),
            q_noise,
            qd_noise,
            episode.obs,
        )
        return reward, dict(zip(self.reward_names, terms, strict=True)), fell, forward

    def _fallen(self, s: StepQuantities) -> np.ndarray:
        tilted, low, touched = self.fall_causes(s.gravity).values()
        return tilted | low | touched

    def fall_causes(self, gravity: np.ndarray | None = None) -> dict[str, np.ndarray]:
        """Which of the termination's conditions hold for each robot now: {"tilted": more
        than `max_tilt` from upright, "low": base under `min_height` above the terrain,
        "touched": a terminal link in contact}, each [N] bool. `gravity` [N, 3] is the
        projected gravity when the caller has it."""
        if gravity is None:
            gravity = projected_gravity(self.kinematics.base()[1])
        term = self.config.termination
        return {
            "tilted": gravity[:, 2] > -np.cos(term.max_tilt),
            "low": self.base_height() < term.min_height,
            "touched": np.count_nonzero(self.sim.sensordata[:, self.terminal_sensors] > 0, axis=1)
            > 0,
        }

    def base_height(self, ids: Index = ALL) -> np.ndarray:
        """Base height above the terrain under it [K] (m) of robots `ids`."""
        return self.sim.view("qpos", ids)[:, 2] - self.ground_height(ids)

    def ground_height(self, ids: Index = ALL) -> np.ndarray:
        """The terrain's height [K] (m) under the bases of robots `ids`."""
        if self.terrain is None:
            return self._flat_ground[ids]
        return self.terrain.height_at(self.sim.view("qpos", ids)[:, :2])

    def _walked(self, ids: np.ndarray) -> np.ndarray:
        start = self.episode.origins[ids, :2]
        return np.linalg.norm(self.sim.view("qpos", ids)[:, :2] - start, axis=1)

    def _observe(self, s: StepQuantities | None = None, ids: Index = ALL) -> np.ndarray:
        """Global observations [K, D] of robots `ids` (all, when computed from this step's
        quantities `s`), with the noise of motor_noise applied."""
        if s is None:
            _, rotation, _, _ = self.kinematics.base(ids)
            gravity = projected_gravity(rotation)
            phase = self.gait.clock(self.episode.episode_step[ids] * self.dt)
            q, qd = self.kinematics.joints(ids)
        else:
            gravity, phase, q, qd = s.gravity, s.phase, s.q, s.qd
        q, qd = self.malfunctions.observed(q, qd, self.rng)
        groups = {
            "gravity": gravity,
            "clock": ReferenceGait.clock_observation(phase),
            "joint_pos": q - self.default_pose,
            "joint_vel": qd * self.config.dof_vel_scale,
        }
        if self.config.last_action == "applied":
            groups["last_action"] = self.episode.actions[ids]
        elif self.config.last_action == "own":
            groups["last_action"] = self.episode.own_actions[ids]
        if "command" in self.layout.slices:
            groups["command"] = self.commands.values[ids]
        return self.layout.assemble(groups)

    def state(self, ids: Index = ALL) -> np.ndarray:
        """Privileged state [K, state_dim] float32 of robots `ids` for centralized critics: the
        global obs, base linear and angular velocity (base frame), height above terrain, foot
        contacts, command, terrain level."""
        _, _, lin_vel, ang_vel = self.kinematics.base(ids)
        levels = self.curriculum.levels if self.curriculum is not None else self._no_levels
        contacts = (self.sim.sensordata[ids][:, self.foot_sensors] > 0).astype(np.float64)
        return np.concatenate(
            [
                self.episode.obs[ids],
                lin_vel,
                ang_vel,
                self.base_height(ids)[:, None],
                contacts,
                self.commands.values[ids],
                levels[ids, None],
            ],
            axis=1,
        ).astype(np.float32)

    # -- checks, and the malfunctions of robustness tests -------------------------------------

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
        return actions

    def _take_actions(self, actions: np.ndarray) -> np.ndarray:
        """Makes actions [N, n] this step's (clipped; the previous ones become the last
        actions) and returns their PD targets [N, n]; NaN or inf actions are a ValueError that
        changes nothing."""
        episode, malfunctions = self.episode, self.malfunctions
        targets, bad = compiled_task.apply_actions(
            actions,
            episode.actions,
            episode.last_actions,
            self.action_low,
            self.action_high,
            self.action_offset,
            self.config.control.action_scale,
            malfunctions.stuck,
            malfunctions.angle,
        )
        if bad >= 0:
            robot, motor = divmod(bad, self.robot.num_motors)
            raise ValueError(
                "actions contain NaN or inf (first at robot "
                f"{robot}, motor '{self.robot.motors[motor]}')"
            )
        return targets

    def report_own_actions(self, own: np.ndarray) -> None:
        """Each motor's branch's own output [N, n] in the step about to be taken, for the
        `last_action: own` observation (the multi-agent view calls this)."""
        self.episode.own_actions[:] = own
        self._own_reported = True
