"""The walking task of a step as one compiled kernel: quantities, reward terms, falls and
observations of N robots in a single call (numba), instead of some hundred small NumPy calls.

A NumPy call costs 1-3 µs whatever its size, so the single robot of a PettingZoo env paid
about 150 µs a step for the task against about 50 µs of physics; this kernel takes a few.
The NumPy code (`Kinematics`, `ReferenceGait`, `Rewards`, `LocomotionEnv._fallen` and
`_observe`) stays the specification: tests check the kernel against it term by term. Envs
with a held object use that code (their terms read the object's quantities). Every env takes
its actions (checked, clipped, turned into PD targets) through `apply_actions`.

Shapes: N robots, n motors, F feet, T enabled reward terms, D observation.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numba
import numpy as np

if TYPE_CHECKING:
    from mademos.envs.locomotion import LocomotionEnv

# the terms the kernel computes, in the order of its term ids
TERMS = (
    "tracking_lin_vel",
    "tracking_ang_vel",
    "lin_vel_z",
    "ang_vel_xy",
    "orientation",
    "torques",
    "action_rate",
    "dof_pos_limits",
    "collision",
    "gait_pose",
    "gait_contact",
)
# where each observation group starts (-1: not observed), in the kernel's `offsets`
GROUPS = ("gravity", "clock", "joint_pos", "joint_vel", "last_action", "command")


def supports(env: LocomotionEnv) -> bool:
    """The kernel computes this env's task: no held object, and only the terms it knows."""
    return env.held_object is None and all(name in TERMS for name in env.reward_names)


class CompiledTask:
    """One env's task as the kernel computes it: its constant arrays, and the call.

    Args:
        env: the env whose task this computes (read once: its indices, gait, reward scales,
            limits and observation layout).
    """

    def __init__(self, env: LocomotionEnv):
        config, rewards, gait = env.config, env.rewards, env.gait
        qpos, qvel = env.sim.slices["qpos"], env.sim.slices["qvel"]
        sensors = (env.torque_sensors, env.foot_sensors, env.penalized_sensors)
        slices = env.layout.slices
        term = config.termination
        scalars = [
            env.dt,
            config.gait.period,
            config.gait.duty,
            rewards.tracking_exponent,
            rewards.pose_exponent,
            float(rewards.config.only_positive),
            -np.cos(term.max_tilt),  # the gravity z in the base frame beyond which it fell
            term.min_height,
            config.dof_vel_scale,
        ]
        self.constants = (  # the kernel's arguments after a step's arrays
            (qpos.start + env.kinematics.qpos_ids).astype(np.int64),
            (qvel.start + env.kinematics.qvel_ids).astype(np.int64),
            np.array([qpos.start, qvel.start], dtype=np.int64),
            *(np.asarray(s, dtype=np.int64) for s in (*sensors, env.terminal_sensors)),
            gait.default_pose,
            gait.amplitude,
            gait.phase,
            gait.foot_phase,
            np.array([TERMS.index(name) for name, _, _ in rewards.terms], dtype=np.int64),
            np.array([weight for _, _, weight in rewards.terms]),
            rewards.soft_lower,
            rewards.soft_upper,
            np.array(scalars),
            np.array([slices[g].start if g in slices else -1 for g in GROUPS], dtype=np.int64),
            env.robot.default_pose.astype(np.float64),
        )

    def evaluate(self, *step: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """One step's task for every robot after its physics.

        Args, in this order:
            state: [N, nstate] physics states; sensordata: [N, nsensordata].
            actions, last_actions: [N, n] this step's and the previous step's actions.
            observed_actions: [N, n] what the `last_action` observation shows.
            episode_step: [N] control steps since the reset (the gait clock).
            command: [N, 3] velocity targets.
            ground: [N] terrain height under each base [m].
            q_noise, qd_noise: [N, n] noise added to the observed joint positions and
                velocities.
            obs: [N, D] float32, written with the observations.

        Returns:
            (reward [N], weighted terms [T, N] in the config's order, fell [N] bool, forward
            velocity [N] in the base frame).
        """
        return _evaluate(step, self.constants)


@numba.njit(cache=True)
def apply_actions(actions, applied, last_actions, low, high, offset, scale, stuck, angle):
    """Takes a step's actions [N, n]: the applied ones move to `last_actions`, the new ones are
    clipped to [low, high] [n] into `applied`. Returns (PD targets [N, n]: offset + scale x
    action, stuck motors at their `angle` [n]; -1), or, changing nothing, (unset targets; the
    flat index of the first NaN or inf action)."""
    num_robots, n = actions.shape
    targets = np.empty((num_robots, n))
    for k in range(num_robots):
        for i in range(n):
            if not np.isfinite(actions[k, i]):
                return targets, k * n + i
    for k in range(num_robots):
        for i in range(n):
            last_actions[k, i] = applied[k, i]
            applied[k, i] = min(max(actions[k, i], low[i]), high[i])
            targets[k, i] = angle[i] if stuck[i] else offset[i] + scale * applied[k, i]
    return targets, -1


@numba.njit(cache=True)
def _rotation(qpos: np.ndarray, start: int) -> np.ndarray:
    """Base->world rotation [3, 3] of the quaternion (w, x, y, z) at qpos[start + 3:]."""
    w, x, y, z = qpos[start + 3], qpos[start + 4], qpos[start + 5], qpos[start + 6]
    r = np.empty((3, 3))
    r[0, 0] = 1.0 - 2.0 * (y * y + z * z)
    r[0, 1] = 2.0 * (x * y - w * z)
    r[0, 2] = 2.0 * (x * z + w * y)
    r[1, 0] = 2.0 * (x * y + w * z)
    r[1, 1] = 1.0 - 2.0 * (x * x + z * z)
    r[1, 2] = 2.0 * (y * z - w * x)
    r[2, 0] = 2.0 * (x * z - w * y)
    r[2, 1] = 2.0 * (y * z + w * x)
    r[2, 2] = 1.0 - 2.0 * (x * x + y * y)
    return r


@numba.njit(cache=True)
def _evaluate(step, constants):
    """`CompiledTask.evaluate`'s kernel: `step`, the step's arrays, and `constants`, the env's
    (the orders of `CompiledTask.evaluate` and of `CompiledTask.constants`)."""
    state, sensordata, actions, last_actions, observed_actions, episode_step = step[:6]
    command, ground, q_noise, qd_noise, obs = step[6:]
    qpos_ids, qvel_ids, base, torque_sensors, foot_sensors, penalized_sensors = constants[:6]
    terminal_sensors, gait_pose, amplitude, joint_phase, foot_phase = constants[6:11]
    term_ids, weights, soft_lower, soft_upper, scalars, offsets, default_pose = constants[11:]
    num_robots = state.shape[0]
    dt, period, duty, tracking, pose_kernel, only_positive = scalars[:6]
    upright, min_height, vel_scale = scalars[6], scalars[7], scalars[8]
    reward = np.zeros(num_robots)
    terms = np.empty((len(term_ids), num_robots))
    fell = np.empty(num_robots, dtype=np.bool_)
    forward = np.empty(num_robots)
    values = np.empty(len(TERMS))
    joints = (qpos_ids, torque_sensors, gait_pose, amplitude, joint_phase, soft_lower, soft_upper)
    for k in range(num_robots):
        s, sensors = state[k], sensordata[k]
        v, angular, gravity = _base_motion(s, base)
        phase = np.mod(episode_step[k] * dt / period, 1.0)

        _term_values(
            values,
            s,
            sensors,
            actions[k],
            last_actions[k],
            v,
            angular,
            gravity,
            phase,
            command[k],
            joints,
            (foot_sensors, foot_phase),
            penalized_sensors,
            (tracking, pose_kernel, duty),
        )
        total = 0.0
        for t in range(len(term_ids)):
            terms[t, k] = weights[t] * values[term_ids[t]]
            total += terms[t, k]
        reward[k] = max(total, 0.0) if only_positive else total

        touched = False
        for c in range(len(terminal_sensors)):
            touched |= sensors[terminal_sensors[c]] > 0
        fell[k] = gravity[2] > upright or s[base[0] + 2] - ground[k] < min_height or touched
        forward[k] = v[0]

        _observe(
            obs[k],
            offsets,
            gravity,
            phase,
            s,
            qpos_ids,
            qvel_ids,
            q_noise[k],
            qd_noise[k],
            default_pose,
            vel_scale,
            observed_actions[k],
            command[k],
        )
    return reward, terms, fell, forward


@numba.njit(cache=True)
def _base_motion(s, base):
    """One robot's base motion from its state `s`: linear velocity [3] in the base frame,
    angular velocity and projected gravity (3 each)."""
    rotation = _rotation(s, base[0])
    v = np.empty(3)
    for j in range(3):  # world -> base frame: v_base = R^T v_world
        v[j] = (
            s[base[1]] * rotation[0, j]
            + s[base[1] + 1] * rotation[1, j]
            + s[base[1] + 2] * rotation[2, j]
        )
    angular = (s[base[1] + 3], s[base[1] + 4], s[base[1] + 5])
    return v, angular, (-rotation[2, 0], -rotation[2, 1], -rotation[2, 2])


@numba.njit(cache=True)
def _term_values(
    values,
    s,
    sensors,
    actions,
    last_actions,
    v,
    angular,
    gravity,
    phase,
    command,
    joints,
    feet,
    penalized_sensors,
    kernels,
):
    """One robot's unweighted reward terms, in `TERMS` order, into `values` [len(TERMS)]:
    from its state `s`, sensors, this and the last action [n], base velocity `v` [3] (base
    frame), angular velocity and projected gravity (3 each), gait phase and command [3];
    `joints` and `feet` are the env's per-joint and per-foot constants."""
    qpos_ids, torque_sensors, gait_pose, amplitude, joint_phase, soft_lower, soft_upper = joints
    foot_sensors, foot_phase = feet
    n, num_feet = len(qpos_ids), len(foot_sensors)
    wx, wy, wz = angular
    gx, gy, _ = gravity
    tracking, pose_kernel, duty = kernels
    torques = 0.0
    action_rate = 0.0
    limits = 0.0
    pose_error = 0.0
    for i in range(n):
        q = s[qpos_ids[i]]
        torque = sensors[torque_sensors[i]]
        change = actions[i] - last_actions[i]
        torques += torque * torque
        action_rate += change * change
        limits += max(soft_lower[i] - q, 0.0) + max(q - soft_upper[i], 0.0)
        reference = gait_pose[i] + amplitude[i] * np.sin(2 * np.pi * (phase + joint_phase[i]))
        pose_error += (q - reference) ** 2
    on_pattern = 0
    for f in range(num_feet):
        touching = sensors[foot_sensors[f]] > 0
        stance = np.mod(phase + foot_phase[f], 1.0) < duty
        on_pattern += touching == stance
    body_contacts = 0
    for c in range(len(penalized_sensors)):
        body_contacts += sensors[penalized_sensors[c]] > 0

    ex, ey, eyaw = command[0] - v[0], command[1] - v[1], command[2] - wz
    values[0] = np.exp((ex * ex + ey * ey) * tracking)
    values[1] = np.exp(eyaw * eyaw * tracking)
    values[2] = v[2] ** 2
    values[3] = wx * wx + wy * wy
    values[4] = gx * gx + gy * gy
    values[5] = torques
    values[6] = action_rate
    values[7] = limits
    values[8] = float(body_contacts)
    values[9] = np.exp(pose_error * pose_kernel)
    values[10] = on_pattern * (1.0 / num_feet) if num_feet else 0.0


@numba.njit(cache=True)
def _observe(
    o,
    offsets,
    gravity,
    phase,
    s,
    qpos_ids,
    qvel_ids,
    q_noise,
    qd_noise,
    default_pose,
    vel_scale,
    observed_actions,
    command,
):
    """Writes one robot's observation `o` [D] in place: each group at its offset in
    `offsets` (gravity, clock, joint positions, velocities, last actions, command; -1 where
    the layout has none)."""
    n = len(qpos_ids)
    if offsets[0] >= 0:
        o[offsets[0]], o[offsets[0] + 1], o[offsets[0] + 2] = gravity
    if offsets[1] >= 0:
        angle = 2 * np.pi * phase
        o[offsets[1]], o[offsets[1] + 1] = np.sin(angle), np.sin(angle + np.pi / 2)
    for i in range(n):
        if offsets[2] >= 0:
            o[offsets[2] + i] = s[qpos_ids[i]] + q_noise[i] - default_pose[i]
        if offsets[3] >= 0:
            o[offsets[3] + i] = (s[qvel_ids[i]] + qd_noise[i]) * vel_scale
        if offsets[4] >= 0:
            o[offsets[4] + i] = observed_actions[i]
    if offsets[5] >= 0:
        for j in range(3):
            o[offsets[5] + j] = command[j]
