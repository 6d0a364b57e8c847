"""Typed environment config. Defaults are the paper's settings; `configs/envs/*.yaml` fill in
each registered env (robot, gait, reward scales)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from mademos.envs.builder import BuilderConfig
from mademos.envs.terrain import TerrainConfig


@dataclass
class SimConfig(BuilderConfig):
    """Physics: the model builder's settings (PD gains kp=40, kd=1 as in the paper, timestep,
    armature, friction, self-collision) plus how the batch is stepped. The policy runs at
    1 / (timestep * substeps) = 50 Hz by default (paper).

    Attributes:
        substeps: physics steps per control step.
        nthread: worker threads stepping the batch.
    """

    substeps: int = 4
    nthread: int = 2

    def __post_init__(self):
        super().__post_init__()
        if self.timestep <= 0 or self.substeps < 1 or self.nthread < 1:
            raise ValueError("timestep must be positive, substeps and nthread at least 1")


@dataclass
class ControlConfig:
    """Actions are offsets from the standing pose (with the holding arms in their grasp
    posture in a held-object task): target = action_offset + action_scale * action.

    Attributes:
        action_scale: radians (or metres) per unit of action.
    """

    action_scale: float = 0.25

    def __post_init__(self):
        if self.action_scale <= 0:
            raise ValueError("action_scale must be positive")


@dataclass
class CommandConfig:
    """The velocity target. Fixed forward velocity by default; optional random commands.

    Attributes:
        forward_velocity: the fixed forward target [m/s] along the robot's heading.
        random: sample (vx, vy, yaw rate) commands; adds a `command` observation category.
        vx_range, vy_range, yaw_range: sampling ranges [m/s, m/s, rad/s].
        resample_s: seconds between command resamples.
    """

    forward_velocity: float = 0.5
    random: bool = False
    vx_range: tuple[float, float] = (-0.5, 1.0)
    vy_range: tuple[float, float] = (-0.3, 0.3)
    yaw_range: tuple[float, float] = (-1.0, 1.0)
    resample_s: float = 10.0

    @property
    def top_speed(self) -> float:
        """The fastest horizontal velocity a command asks for [m/s]."""
        if not self.random:
            return abs(self.forward_velocity)
        return float(np.hypot(max(map(abs, self.vx_range)), max(map(abs, self.vy_range))))


@dataclass
class JointGait:
    """A motor's reference trajectory: default + amplitude * sin(2 pi (phase_clock + phase))."""

    amplitude: float = 0.0
    phase: float = 0.0


@dataclass
class GaitConfig:
    """The periodic reference gait that the style reward tracks (we have no motion capture).

    Attributes:
        period: gait cycle [s]; the clock observation runs at this period.
        joints: motor name -> its reference swing; motors not listed hold their default.
        feet: foot link -> phase offset; a foot is in stance while (clock + offset) mod 1 < duty.
        duty: stance fraction of the cycle.
    """

    period: float = 0.5
    joints: dict[str, JointGait] = field(default_factory=dict)
    feet: dict[str, float] = field(default_factory=dict)
    duty: float = 0.5

    def __post_init__(self):
        if self.period <= 0 or not 0 < self.duty < 1:
            raise ValueError("gait period must be positive and duty in (0, 1)")


@dataclass
class RewardConfig:
    """Reward = task terms + style terms; each term's scale multiplies its value times dt.

    Attributes:
        scales: term name -> weight; terms with weight 0 are not computed.
        tracking_sigma: velocity-tracking kernel width [(m/s)^2].
        pose_sigma: gait-pose kernel width [rad^2].
        soft_limit: fraction of the joint range beyond which the joint-limit term counts.
        only_positive: clip the summed reward at zero (legged_gym's default).
    """

    scales: dict[str, float] = field(
        default_factory=lambda: {
            "tracking_lin_vel": 1.0,
            "tracking_ang_vel": 0.5,
            "lin_vel_z": -2.0,
            "ang_vel_xy": -0.05,
            "orientation": -1.0,
            "torques": -1e-4,
            "action_rate": -0.01,
            "dof_pos_limits": -5.0,
            "collision": -1.0,
            "gait_pose": 0.5,
            "gait_contact": 0.3,
        }
    )
    tracking_sigma: float = 0.25
    pose_sigma: float = 0.05
    soft_limit: float = 0.9
    only_positive: bool = True


@dataclass
class TerminationConfig:
    """When an episode ends early.

    Attributes:
        max_tilt: base tilt from upright [rad] beyond which the robot has fallen.
        min_height: base height above the terrain [m] below which it has fallen.
        contact_links: links (name substrings) whose ground contact ends the episode; empty:
            the root link.
        penalized_links: links (name substrings) whose ground contact is penalized (the
            `collision` term).
    """

    max_tilt: float = 1.0
    min_height: float = 0.12
    contact_links: list[str] = field(default_factory=list)
    penalized_links: list[str] = field(default_factory=list)


@dataclass
class DomainRandConfig:
    """Randomization for robust policies.

    Attributes:
        variants: model variants with randomized friction / added mass (0: none).
        friction_range: friction coefficient range of the variants.
        added_mass_range: mass [kg] added to the base in the variants.
        push_interval_s: seconds between pushes (0: no pushes).
        push_velocity: largest horizontal base velocity change of a push [m/s].
        init_joint_noise: uniform noise on initial joint angles [rad].
    """

    variants: int = 0
    friction_range: tuple[float, float] = (0.5, 1.25)
    added_mass_range: tuple[float, float] = (-1.0, 1.0)
    push_interval_s: float = 0.0
    push_velocity: float = 0.5
    init_joint_noise: float = 0.05


OBJECT_SHAPES = ("box", "capsule", "cylinder")


@dataclass
class HeldObjectConfig:
    """An object the robot carries in its hands (the transfer tasks: a box, a stick, a cup).

    The object is a free rigid body welded to each holding hand; it touches the ground but not
    the robot. The hands hold it at `held_position` in front of the base, the arms in the
    posture that inverse kinematics finds for the grasp; the arms start every episode there.

    Attributes:
        name: the object's body name in the MuJoCo model.
        shape: `box`, `capsule` or `cylinder` (a cup: its axis is the object's z).
        size: MuJoCo geom size [m]: half-extents (box), or radius and half-length.
        axis: a capsule's or cylinder's axis in the object's frame (the object's frame is the
            base's while held).
        mass: [kg].
        held_position: the object's centre in the base frame while held [m].
        hands: holding link -> the grasp point in the object's frame [m] (where that hand's
            origin sits).
        grip_force: the grip gives (the object is dropped) when the mean force the hands
            apply to the object over a control step passes this [N].
        spill_tilt: the object's axis tilting this far from vertical [rad] spills it (a cup);
            None: it cannot spill.
        compensate_gravity: the task's grasp controller adds to each target angle the static
            torque of holding the posture and the object, over the motor's kp, so that a PD
            arm holds the posture rather than sagging by torque / kp (derived gains let a
            joint give 0.05 rad under its standing load; over a waist, shoulder and elbow the
            sags add up to tip a cup). The bundled humanoid's tasks turn it off: the paper's
            controller holds the posture alone.
    """

    name: str = "box"
    shape: str = "box"
    size: list[float] = field(default_factory=lambda: [0.1, 0.1, 0.1])
    axis: list[float] = field(default_factory=lambda: [0.0, 0.0, 1.0])
    mass: float = 0.5
    held_position: list[float] = field(default_factory=lambda: [0.25, 0.0, 0.2])
    hands: dict[str, list[float]] = field(default_factory=dict)
    grip_force: float = 20.0
    spill_tilt: float | None = None
    compensate_gravity: bool = True

    def __post_init__(self):
        if self.shape not in OBJECT_SHAPES:
            raise ValueError(f"shape must be one of {', '.join(OBJECT_SHAPES)}, got '{self.shape}'")
        if len(self.size) != 3 - (self.shape != "box"):
            raise ValueError(f"a {self.shape} has {3 - (self.shape != 'box')} sizes")
        if min(self.size) <= 0 or self.mass <= 0 or self.grip_force <= 0:
            raise ValueError("size, mass and grip_force must be positive")
        if not self.hands:
            raise ValueError("hands names at least one holding link")
        points = [self.held_position, self.axis, *self.hands.values()]
        if any(len(p) != 3 for p in points):
            raise ValueError("held_position, axis and each hand's grasp point are 3 numbers")
        if not any(self.axis):
            raise ValueError("axis must not be zero")


MALFUNCTION_KINDS = ("noise", "stuck")
LAST_ACTIONS = ("applied", "own", "none")


@dataclass
class MalfunctionConfig:
    """A broken motor, for robustness tests (the paper's out-of-distribution observation and
    stuck motor). It applies to every robot of the env, from its construction on.

    Attributes:
        kind: `noise`: Gaussian noise of std `level` on the motors' observed position and
            velocity (the physics is untouched); `stuck`: the motors held at `level` radians
            from their standing pose, whatever the policy commands.
        motors: the motors it breaks.
        branch: or every motor of this branch.
        level: the noise's std (>= 0), or the stuck angle's offset [rad] from the standing pose
            (within the joint's range).
    """

    kind: str = "noise"
    motors: list[str] = field(default_factory=list)
    branch: str | None = None
    level: float = 0.0

    def __post_init__(self):
        if self.kind not in MALFUNCTION_KINDS:
            raise ValueError(f"malfunction kind must be noise or stuck, got '{self.kind}'")
        if bool(self.motors) == (self.branch is not None):
            raise ValueError("a malfunction names its motors or one branch (exactly one of them)")
        if self.kind == "noise" and self.level < 0:
            raise ValueError(f"a noise level is a standard deviation, >= 0; got {self.level}")


@dataclass
class EnvConfig:
    """One registered environment.

    Attributes:
        robot: a bundled robot name or a URDF path.
        branches: optional branch override (name -> joints).
        feet: optional foot links (default: leaves of leg branches).
        default_angles: the standing pose, motor -> angle [rad] (others: 0 clipped into the
            joint range); for a bundled robot, resolving an env fills in its pose file's
            angles under these, so that a run records the pose it trained from.
        base_height: the base's starting height [m] (None: derived from the model).
        episode_length_s: episode length [s] (paper: 20 s).
        dof_vel_scale: joint velocities are observed times this.
        terrain: heightfield terrain, or None for a flat plane.
        curriculum: move robots between terrain levels by how far they walk.
        malfunctions: broken motors (robustness tests).
        held_object: an object carried in the hands (transfer tasks), or None.
        last_action: what the `last_action` observation holds: `applied`, the action the
            robot applied (the sum of every agent's output on the motor, clipped); `own`, the
            branch's own output on its motors (the multi-agent views report it; branches may
            not share motors); `none`, no last-action observation.
    """

    robot: str = "quadruped"
    branches: dict[str, list[str]] | None = None
    feet: list[str] | None = None
    default_angles: dict[str, float] | None = None
    base_height: float | None = None
    episode_length_s: float = 20.0
    dof_vel_scale: float = 0.05
    sim: SimConfig = field(default_factory=SimConfig)
    control: ControlConfig = field(default_factory=ControlConfig)
    commands: CommandConfig = field(default_factory=CommandConfig)
    gait: GaitConfig = field(default_factory=GaitConfig)
    rewards: RewardConfig = field(default_factory=RewardConfig)
    termination: TerminationConfig = field(default_factory=TerminationConfig)
    domain_rand: DomainRandConfig = field(default_factory=DomainRandConfig)
    terrain: TerrainConfig | None = None
    curriculum: bool = True
    malfunctions: list[MalfunctionConfig] = field(default_factory=list)
    held_object: HeldObjectConfig | None = None
    last_action: str = "applied"

    def __post_init__(self):
        if self.episode_length_s <= 0:
            raise ValueError("episode_length_s must be positive")
        if self.last_action not in LAST_ACTIONS:
            raise ValueError(
                f"last_action must be one of {', '.join(LAST_ACTIONS)}, got '{self.last_action}'"
            )

    @property
    def dt(self) -> float:
        """Control period [s]."""
        return self.sim.timestep * self.sim.substeps
