"""Model-based branch controllers: what drives a branch in place of a learned policy.

A branch controller has the per-agent interface of the multi-agent view in local action mode:
the observations of the agents it drives ({agent: [N, d_i]}, or {agent: [d_i]} for one robot)
in, each agent's actions on its own branch's motors ({agent: [N, m_i]} or [m_i]) out, in
action units (target = env.action_offset + action_scale * action). `mademos.workflows.transfer`
puts controllers and learned branch policies together.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from mademos.envs.held_object import holding_torques
from mademos.envs.locomotion import LocomotionEnv
from mademos.errors import ConfigError


class PostureController:
    """Holds the motors of some branches at fixed angles; the env's PD actuators track them.

    Args:
        env: the batched env (its robot, standing pose and action scale).
        agents: the branches it drives.
        angles: motor -> angle [rad] for motors of those branches; the others hold their
            standing angle.
        name: what reports call it.

    Attributes:
        agents: the branches it drives.
        actions: agent -> [m_i] its constant own-motor action. A motor that several driven
            branches share (a waist on the way to both arms) gets its action from the first of
            them alone: the robot's action is the sum of the agents', so it would count twice.
    """

    def __init__(
        self,
        env: LocomotionEnv,
        agents: Sequence[str],
        angles: Mapping[str, float] | None = None,
        name: str = "posture",
    ):
        robot = env.robot
        unknown = [a for a in agents if a not in robot.branches]
        if unknown or not agents:
            raise ConfigError(
                f"a controller drives some of the branches {', '.join(robot.branches)}; got "
                f"{', '.join(unknown) or 'none'}"
            )
        angles = dict(angles or {})
        driven = {m for a in agents for m in robot.branches[a]}
        stray = sorted(set(angles) - driven)
        if stray:
            raise ConfigError(f"controller '{name}' sets motors of no driven branch: {stray}")
        self.name, self.agents = name, tuple(agents)
        scale = env.config.control.action_scale
        self.actions = {}
        given: set[str] = set()  # motors an earlier driven branch already sets
        for agent in self.agents:
            index = robot.motor_indices(agent)
            motors = list(zip(robot.branches[agent], index, strict=True))
            target = np.array([angles.get(m, env.default_pose[i]) for m, i in motors])
            action = (target - env.action_offset[index]) / scale
            action[[m in given for m, _ in motors]] = 0.0
            given.update(m for m, _ in motors)
            self.actions[agent] = action

    def __call__(self, obs: Mapping[str, np.ndarray]) -> dict[str, np.ndarray]:
        """{agent: [N, d_i] or [d_i]} -> {agent: [N, m_i] or [m_i]} for the driven agents."""
        missing = [a for a in self.agents if a not in obs]
        if missing:
            raise ValueError(f"controller '{self.name}' needs the observations of {missing}")
        out = {}
        for agent in self.agents:
            action = self.actions[agent]
            local = np.asarray(obs[agent])
            out[agent] = action.copy() if local.ndim == 1 else np.tile(action, (len(local), 1))
        return out


def grasp_controller(env: LocomotionEnv) -> PostureController:
    """The task's arm controller (`pi_box`, `pi_stick`, `pi_cup`): the arms that hold the env's
    object kept in the grasp posture that inverse kinematics found for it, while the rest of
    the body walks. It drives every branch that holds the object."""
    if env.config.held_object is None:
        raise ConfigError(f"env '{env.name}' holds no object, so it has no grasp controller")
    robot = env.robot
    # a branch holds the object when a motor of its own is in the grasp posture; a motor it
    # shares (G1's waist, on the way to both arms) comes with the holding arm, so the free arm
    # keeps its policy
    shared = set(robot.shared_motors())
    agents = [
        b for b, motors in robot.branches.items() if (set(motors) - shared) & set(env.posture)
    ] or [b for b, motors in robot.branches.items() if set(motors) & set(env.posture)]
    driven = {m for b in agents for m in robot.branches[b]}
    angles = {m: a for m, a in env.posture.items() if m in driven}
    if env.config.held_object.compensate_gravity:
        model = env.model
        torques = holding_torques(model, robot, env.config.held_object, model.key_qpos[0])
        for motor in driven:
            kp = model.actuator_gainprm[model.actuator(motor).id, 0]
            standing = env.default_pose[robot.motors.index(motor)]
            angles[motor] = angles.get(motor, standing) + torques[motor] / kp
    return PostureController(env, agents, angles, name=f"pi_{env.config.held_object.name}")
