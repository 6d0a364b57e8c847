"""Building a MuJoCo model from a `Robot` with `mujoco.MjSpec`.

MuJoCo's own URDF importer drops actuators, fixes the base and fails on `package://` paths, DAE
and ASCII STL meshes and invalid inertias, so the model is built here link by link: a
free-floating base, one position actuator per motor, joint limits, mimic joints held to their
leaders, ground, contact filtering, the sensors the tasks read, and the standing pose as
keyframe 0 (`home`).
"""

from __future__ import annotations

import warnings
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Protocol

import mujoco
import numpy as np
import trimesh
import yourdfpy

from mademos.errors import ConfigError, UrdfError
from mademos.robot import Robot
from mademos.robot.branches import depth_first
from mademos.robot.urdf import ACTUATED_TYPES, UrdfWarning, repaired_inertial, summarized_repairs

MUJOCO_MESH_FORMATS = (".stl", ".obj", ".msh")  # MuJoCo reads only binary STL
MUJOCO_MAX_FACES = 200_000  # MuJoCo refuses a mesh with more
DRAWN_FACES = 50_000  # a visual mesh's budget: cameras draw it, often in software (Mesa)
# Bodies take their inertia from the URDF, but MuJoCo still computes each mesh's own (to frame
# it) and refuses a flat or open mesh's volume; its surface works for every mesh.
MESH_INERTIA = mujoco.mjtMeshInertia.mjMESH_INERTIA_SHELL
GROUND = "ground"
HOME = "home"
STUCK_PREFIX = "stuck_"  # joint equalities that hold a motor still (motor_stuck malfunction)
MIMIC_PREFIX = "mimic_"  # joint equalities that make a mimic joint follow its leader
TORQUE_PREFIX = "torque_"  # actuator-force sensors, one per motor
# Contact bits: robot geoms touch the ground always, each other only with self-collision on.
GROUND_BITS = (1, 0)  # (contype, conaffinity)
ROBOT_BITS = (0, 1)
ROBOT_SELF_BITS = (2, 3)
CONTACT_FOUND = 1 << int(mujoco.mjtConDataField.mjCONDATA_FOUND)
# geom groups: cameras and viewers draw 0-2; collision geoms move to 3 (hidden) when visuals show
VISUAL_GROUP, HIDDEN_GROUP = 1, 3
VISUAL_RGBA = (0.7, 0.7, 0.72, 1.0)
GROUND_CONTACTS = ("all", "feet")
MESH_COLLISIONS = ("mesh", "capsule")
INTEGRATORS = {
    "euler": mujoco.mjtIntegrator.mjINT_EULER,
    "implicitfast": mujoco.mjtIntegrator.mjINT_IMPLICITFAST,
}


@dataclass
class MotorGains:
    """One motor's own PD gains and armature; None: the builder config's value.

    Attributes:
        kp: stiffness [N m / rad].
        kd: damping [N m s / rad].
        armature: rotor inertia [kg m^2].
    """

    kp: float | None = None
    kd: float | None = None
    armature: float | None = None


@dataclass
class BuilderConfig:
    """How a robot becomes a MuJoCo model (defaults: the paper's PD gains).

    Attributes:
        kp: position-actuator stiffness [N m / rad].
        kd: position-actuator damping [N m s / rad].
        timestep: physics step [s].
        armature: rotor inertia added to every motor joint [kg m^2]; keeps small links stable.
        joint_damping: passive damping added to every motor joint [N m s / rad].
        friction: sliding friction of robot and ground contacts.
        self_collision: let the robot's own links collide with each other.
        cylinders_as_capsules: collide URDF cylinders as capsules (much cheaper contacts).
        drop_height: clearance [m] above the ground of the lowest point in the home pose.
        solver_iterations: the most iterations of MuJoCo's constraint solver per physics step
            (its default; it stops earlier where it has converged).
        line_search_iterations: the most line-search iterations in each (MuJoCo's default).
        ground_contact: which links touch the ground: `all`, or `feet` (the robot's feet
            alone; the other links pass through it, and its `collision` reward never fires).
        motor_gains: motor -> its own gains, where they differ from kp, kd and armature (a
            robot without the paper's gains: `envs/motor_gains.py` derives them).
        mesh_collisions: `mesh`, collision meshes as they are (convex hulls), or `capsule`,
            each fitted with a capsule, but the feet's (much cheaper against a heightfield).
        integrator: MuJoCo's `euler` (its default) or `implicitfast`, which integrates the
            actuators' damping implicitly, so that a stiff robot's kd stays stable at the
            timestep.
        visual_meshes: also draw the URDF's visual geometry (no physics: it collides with
            nothing), hiding the collision geometry from cameras; for videos and viewers.
    """

    kp: float = 40.0
    kd: float = 1.0
    timestep: float = 0.005
    armature: float = 0.01
    joint_damping: float = 0.0
    friction: float = 1.0
    self_collision: bool = False
    cylinders_as_capsules: bool = True
    drop_height: float = 0.002
    solver_iterations: int = 100
    line_search_iterations: int = 50
    ground_contact: str = "all"
    motor_gains: dict[str, MotorGains] = field(default_factory=dict)
    mesh_collisions: str = "mesh"
    integrator: str = "euler"
    visual_meshes: bool = False

    def __post_init__(self):
        if self.solver_iterations < 1 or self.line_search_iterations < 1:
            raise ValueError("solver_iterations and line_search_iterations must be at least 1")
        if self.ground_contact not in GROUND_CONTACTS:
            raise ValueError(
                f"ground_contact must be one of {', '.join(GROUND_CONTACTS)}, "
                f"got '{self.ground_contact}'"
            )
        if self.integrator not in INTEGRATORS:
            raise ValueError(
                f"integrator must be one of {', '.join(INTEGRATORS)}, got '{self.integrator}'"
            )
        if self.mesh_collisions not in MESH_COLLISIONS:
            raise ValueError(
                f"mesh_collisions must be one of {', '.join(MESH_COLLISIONS)}, "
                f"got '{self.mesh_collisions}'"
            )
        for motor, gains in self.motor_gains.items():
            given = [v for v in (gains.kp, gains.kd, gains.armature) if v is not None]
            if any(not np.isfinite(v) or v < 0 for v in given):
                raise ValueError(f"motor_gains of '{motor}' must be finite and >= 0")

    def gains(self, motor: str) -> tuple[float, float, float]:
        """(kp, kd, armature) of one motor."""
        own = self.motor_gains.get(motor, MotorGains())
        return tuple(
            default if value is None else value
            for value, default in zip(
                (own.kp, own.kd, own.armature), (self.kp, self.kd, self.armature), strict=True
            )
        )


def ground_material(spec: mujoco.MjSpec, squares: float) -> str:
    """A checkered material for the ground (so that motion shows in videos; no physics),
    `squares` checks per metre; returns its name."""
    spec.add_texture(
        name="checker",
        type=mujoco.mjtTexture.mjTEXTURE_2D,
        builtin=mujoco.mjtBuiltin.mjBUILTIN_CHECKER,
        rgb1=[0.55, 0.6, 0.65],
        rgb2=[0.42, 0.47, 0.52],
        width=64,
        height=64,
    )
    material = spec.add_material(name="ground", texrepeat=[squares, squares], texuniform=True)
    material.textures[int(mujoco.mjtTextureRole.mjTEXROLE_RGB)] = "checker"
    return "ground"


def add_plane(spec: mujoco.MjSpec, friction: float) -> None:
    """The default ground: an infinite plane named `ground`, checkered every 0.5 m."""
    spec.worldbody.add_geom(
        material=ground_material(spec, 2.0),
        name=GROUND,
        type=mujoco.mjtGeom.mjGEOM_PLANE,
        size=[0, 0, 0.05],
        friction=[friction, 0.005, 0.0001],
        contype=GROUND_BITS[0],
        conaffinity=GROUND_BITS[1],
        rgba=[0.55, 0.6, 0.65, 1],
    )


def build_spec(
    robot: Robot,
    config: BuilderConfig | None = None,
    add_ground: Callable[[mujoco.MjSpec, float], None] = add_plane,
) -> mujoco.MjSpec:
    """The robot, its ground and sensors as an `MjSpec`, before the home keyframe.

    Each motor also gets an inactive joint equality `stuck_<motor>`, so that a stuck motor can
    be simulated at run time by switching it on, without rebuilding the model. Each mimic joint
    gets an active joint equality `mimic_<joint>` to its leader.

    Args:
        robot: the parsed robot.
        config: builder settings.
        add_ground: adds a geom named `ground` to the world (plane, heightfield...), given the
            spec and the friction coefficient.
    """
    config = config or BuilderConfig()
    unknown = sorted(set(config.motor_gains) - set(robot.motors))
    if unknown:
        raise ConfigError(
            f"sim.motor_gains names joints that are not motors of {robot.path}: {unknown}"
        )
    with summarized_repairs(robot.path):
        return _robot_spec(robot, config, add_ground)


def _robot_spec(robot: Robot, config: BuilderConfig, add_ground) -> mujoco.MjSpec:
    spec = mujoco.MjSpec()
    spec.modelname = robot.name
    spec.option.timestep = config.timestep
    spec.option.iterations = config.solver_iterations
    spec.option.ls_iterations = config.line_search_iterations
    spec.option.integrator = INTEGRATORS[config.integrator]
    spec.compiler.degree = False
    spec.compiler.inertiafromgeom = mujoco.mjtInertiaFromGeom.mjINERTIAFROMGEOM_FALSE
    spec.worldbody.add_light(
        pos=[0, 0, 4], dir=[0, 0, -1], type=mujoco.mjtLightType.mjLIGHT_DIRECTIONAL
    )
    add_ground(spec, config.friction)
    meshes = _MeshLibrary(spec, robot)
    root = spec.worldbody.add_body(name=robot.root, pos=[0, 0, 1.0])
    root.add_freejoint(name="root")
    root.add_site(name="imu", pos=[0, 0, 0])
    _add_links(robot, root, config, meshes)
    for mimic in robot.mimics.values():
        # MuJoCo's joint equality: joint1 = polycoef[0] + polycoef[1] * joint2 (qpos0 = 0)
        spec.add_equality(
            name=f"{MIMIC_PREFIX}{mimic.name}",
            type=mujoco.mjtEq.mjEQ_JOINT,
            name1=mimic.name,
            name2=mimic.leader,
            data=[mimic.offset, mimic.multiplier, *[0.0] * 10],
        )
    for motor in robot.motors:
        _add_actuator(spec, robot, motor, config)
        # inactive until a malfunction switches it on (eq_active is part of the physics state)
        spec.add_equality(
            name=f"{STUCK_PREFIX}{motor}",
            type=mujoco.mjtEq.mjEQ_JOINT,
            name1=motor,
            active=False,
            solref=[2 * config.timestep, 1.0],
            solimp=[0.95, 0.99, 0.001, 0.5, 2.0],
        )
    _add_sensors(spec, robot)
    return spec


class SceneExtra(Protocol):
    """Something added to the robot's scene (a held object): its bodies first, then, once the
    standing pose is known, its place in the home keyframe."""

    def add_to_spec(self, spec: mujoco.MjSpec) -> None: ...

    def place(self, spec: mujoco.MjSpec, model: mujoco.MjModel, qpos: np.ndarray) -> np.ndarray:
        """The home keyframe's qpos [nq] given the standing one (and any spec edits)."""
        ...


def build_model(
    robot: Robot,
    config: BuilderConfig | None = None,
    add_ground: Callable[[mujoco.MjSpec, float], None] = add_plane,
    ground_height: float = 0.0,
    extra: SceneExtra | None = None,
) -> mujoco.MjModel:
    """The compiled model with keyframe 0 `home`: base height, standing angles, matching ctrl.

    Args:
        ground_height: height [m] of the ground under the origin, where the robot is placed.
        extra: more of the scene (a held object), placed in the home keyframe.
    """
    config = config or BuilderConfig()
    spec = build_spec(robot, config, add_ground)
    if extra is not None:
        extra.add_to_spec(spec)
    model = _compile(spec, robot)
    height = robot.base_height
    if height is None:
        height = _standing_height(model, robot) + config.drop_height
    qpos = standing_qpos(model, robot, ground_height + height)
    if extra is not None:
        qpos = extra.place(spec, model, qpos)
    spec.add_key(name=HOME, qpos=qpos, ctrl=robot.default_pose)
    return _compile(spec, robot)


def _compile(spec: mujoco.MjSpec, robot: Robot) -> mujoco.MjModel:
    try:
        return spec.compile()
    except ValueError as err:
        raise UrdfError(robot.path, f"MuJoCo cannot compile the model: {err}") from None


def standing_qpos(model: mujoco.MjModel, robot: Robot, height: float) -> np.ndarray:
    """qpos [nq] of the standing pose: base upright at `height` [m], motors at their default
    angles, mimic joints where their leaders put them."""
    qpos = model.qpos0.copy()
    qpos[:7] = [0.0, 0.0, height, 1.0, 0.0, 0.0, 0.0]
    default = dict(zip(robot.motors, robot.default_pose, strict=True))
    for motor, angle in default.items():
        qpos[model.jnt_qposadr[model.joint(motor).id]] = angle
    for mimic in robot.mimics.values():
        angle = mimic.offset + mimic.multiplier * default[mimic.leader]
        qpos[model.jnt_qposadr[model.joint(mimic.name).id]] = angle
    return qpos


def _add_links(
    robot: Robot, root: mujoco.MjsBody, config: BuilderConfig, meshes: _MeshLibrary
) -> None:
    """Adds every link below `root` as a body, parents first (a loop: chains of any depth)."""
    bodies = {robot.root: root}
    for link_name, _, joint_name in depth_first(robot.root, robot.child_joints):
        link = robot.urdf.link_map[link_name]
        if joint_name is not None:
            joint = robot.urdf.joint_map[joint_name]
            frame = _origin(joint.origin)
            body = bodies[joint.parent].add_body(
                name=link_name, pos=frame[:3, 3], quat=_quat(frame[:3, :3])
            )
            bodies[link_name] = body
            _add_joint(robot, joint, body, config)
        _add_inertial_and_geoms(robot, link, bodies[link_name], config, meshes)


def _add_joint(
    robot: Robot, joint: yourdfpy.Joint, body: mujoco.MjsBody, config: BuilderConfig
) -> None:
    if joint.type == "fixed":
        return
    assert joint.type in ACTUATED_TYPES, f"Robot refuses joint type {joint.type}"
    kind = mujoco.mjtJoint.mjJNT_SLIDE if joint.type == "prismatic" else mujoco.mjtJoint.mjJNT_HINGE
    axis = joint.axis if joint.axis is not None else np.array([1.0, 0.0, 0.0])
    mj_joint = body.add_joint(
        name=joint.name,
        type=kind,
        axis=axis,
        armature=config.gains(joint.name)[2],
        damping=config.joint_damping + _urdf_damping(joint),
    )
    motor = robot.joints.get(joint.name)  # None for a mimic joint: its leader sets its range
    if motor is not None and np.isfinite(motor.lower):
        mj_joint.range = [motor.lower, motor.upper]
        mj_joint.limited = mujoco.mjtLimited.mjLIMITED_TRUE


def _add_inertial_and_geoms(
    robot: Robot,
    link: yourdfpy.Link,
    body: mujoco.MjsBody,
    config: BuilderConfig,
    meshes: _MeshLibrary,
) -> None:
    mass, inertia = repaired_inertial(robot.path, link)
    origin = _origin(link.inertial.origin if link.inertial is not None else None)
    moments, axes = np.linalg.eigh(inertia)
    if np.linalg.det(axes) < 0:
        axes[:, 0] *= -1
    body.mass = mass
    body.ipos = origin[:3, 3]
    body.iquat = _quat(origin[:3, :3] @ axes)
    body.inertia = moments
    bits = ROBOT_SELF_BITS if config.self_collision else ROBOT_BITS
    if config.ground_contact == "feet" and link.name not in robot.feet:
        bits = (bits[0], bits[1] & ~GROUND_BITS[0])  # the ground's contype bit: not this link
    drawn = config.visual_meshes and any(link.visuals for link in robot.urdf.robot.links)
    for index, collision in enumerate(link.collisions):
        geom = _add_geom(robot, link.name, index, collision, body, config, meshes)
        fitted = config.mesh_collisions == "capsule" and link.name not in robot.feet
        if fitted and collision.geometry.mesh is not None:
            geom.type = mujoco.mjtGeom.mjGEOM_CAPSULE  # MuJoCo fits it to the mesh
        geom.contype, geom.conaffinity = bits
        geom.friction = [config.friction, 0.005, 0.0001]
        geom.rgba = [0.8, 0.45, 0.2, 1]
        if drawn:
            geom.group = HIDDEN_GROUP
    for index, visual in enumerate(link.visuals if drawn else []):
        geom = _add_geom(robot, link.name, index, visual, body, config, meshes, "visual")
        geom.contype = geom.conaffinity = 0
        geom.group = VISUAL_GROUP
        color = visual.material.color if visual.material is not None else None
        geom.rgba = VISUAL_RGBA if color is None else np.asarray(color.rgba, dtype=float)


def _add_geom(
    robot, link_name, index, element, body, config, meshes, role="collision"
) -> mujoco.MjsGeom:
    """A geom for a URDF `<collision>` or `<visual>` element (its shape and place)."""
    geometry = element.geometry
    if geometry is None:
        raise UrdfError(robot.path, f"link '{link_name}' has a {role} with no geometry")
    frame = _origin(element.origin)
    geom = body.add_geom(
        name=f"{link_name}_{role}_{index}", pos=frame[:3, 3], quat=_quat(frame[:3, :3])
    )
    if geometry.box is not None:
        geom.type = mujoco.mjtGeom.mjGEOM_BOX
        geom.size = np.asarray(geometry.box.size) / 2
    elif geometry.sphere is not None:
        geom.type = mujoco.mjtGeom.mjGEOM_SPHERE
        geom.size = [geometry.sphere.radius, 0, 0]
    elif geometry.cylinder is not None:
        capsule = config.cylinders_as_capsules and role == "collision"
        geom.type = mujoco.mjtGeom.mjGEOM_CAPSULE if capsule else mujoco.mjtGeom.mjGEOM_CYLINDER
        geom.size = [geometry.cylinder.radius, geometry.cylinder.length / 2, 0]
    elif geometry.mesh is not None:
        geom.type = mujoco.mjtGeom.mjGEOM_MESH
        budget = DRAWN_FACES if role == "visual" else MUJOCO_MAX_FACES
        geom.meshname = meshes.add(link_name, geometry.mesh, budget)
    else:
        raise UrdfError(robot.path, f"link '{link_name}' has a {role} with no geometry")
    return geom


def _add_actuator(
    spec: mujoco.MjSpec, robot: Robot, motor_name: str, config: BuilderConfig
) -> None:
    motor = robot.joints[motor_name]
    actuator = spec.add_actuator(
        name=motor_name, target=motor_name, trntype=mujoco.mjtTrn.mjTRN_JOINT
    )
    kp, kd, _ = config.gains(motor_name)
    actuator.set_to_position(kp=kp, kv=kd)
    if np.isfinite(motor.lower):
        actuator.ctrlrange = [motor.lower, motor.upper]
        actuator.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
    if np.isfinite(motor.effort):
        actuator.forcerange = [-motor.effort, motor.effort]
        actuator.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE


def _add_sensors(spec: mujoco.MjSpec, robot: Robot) -> None:
    """Base IMU (orientation, gyro, local linear velocity), actuator forces and ground contacts.

    `torque_<motor>` is the force its actuator applied in the last physics step (after the
    forcerange clip). `contact_<link>` counts contacts between that link's geoms and the
    ground: one per foot, and one per other link that has collision geometry (for body-contact
    terminations).
    """
    site = mujoco.mjtObj.mjOBJ_SITE
    spec.add_sensor(
        name="base_quat",
        type=mujoco.mjtSensor.mjSENS_FRAMEQUAT,
        objtype=mujoco.mjtObj.mjOBJ_BODY,
        objname=robot.root,
    )
    spec.add_sensor(
        name="base_gyro", type=mujoco.mjtSensor.mjSENS_GYRO, objtype=site, objname="imu"
    )
    spec.add_sensor(
        name="base_linvel", type=mujoco.mjtSensor.mjSENS_VELOCIMETER, objtype=site, objname="imu"
    )
    for motor in robot.motors:
        spec.add_sensor(
            name=f"{TORQUE_PREFIX}{motor}",
            type=mujoco.mjtSensor.mjSENS_ACTUATORFRC,
            objtype=mujoco.mjtObj.mjOBJ_ACTUATOR,
            objname=motor,
        )
    for link in robot.urdf.robot.links:
        if link.collisions:
            spec.add_sensor(
                name=f"contact_{link.name}",
                type=mujoco.mjtSensor.mjSENS_CONTACT,
                objtype=mujoco.mjtObj.mjOBJ_BODY,
                objname=link.name,
                reftype=mujoco.mjtObj.mjOBJ_GEOM,
                refname=GROUND,
                intprm=[CONTACT_FOUND, 0, 1],  # dataspec, reduce, num,
            )


def colliding_geoms(model: mujoco.MjModel) -> np.ndarray:
    """[ngeom] whether each geom is a robot's (not the world's) and collides (not a visual)."""
    return (model.geom_bodyid > 0) & ((model.geom_contype != 0) | (model.geom_conaffinity != 0))


def _standing_height(model: mujoco.MjModel, robot: Robot) -> float:
    """Root height that puts the lowest robot geom point of the standing pose at z = 0."""
    data = mujoco.MjData(model)
    data.qpos[:] = standing_qpos(model, robot, 0.0)
    mujoco.mj_kinematics(model, data)
    base = model.body(robot.root).id
    robot_geoms = colliding_geoms(model) & (model.body_rootid[model.geom_bodyid] == base)
    centers = model.geom_aabb[:, :3]
    halves = model.geom_aabb[:, 3:]
    lowest = np.inf
    for g in np.flatnonzero(robot_geoms):
        rotation = data.geom_xmat[g].reshape(3, 3)
        center_z = data.geom_xpos[g, 2] + rotation[2] @ centers[g]
        lowest = min(lowest, center_z - np.abs(rotation[2]) @ halves[g])
    if not np.isfinite(lowest):
        raise UrdfError(robot.path, "has no collision geometry to stand on")
    return float(-lowest)


class _MeshLibrary:
    """Adds each mesh (file, scale and face budget) to the spec once, converting formats MuJoCo
    cannot read and decimating meshes over the budget."""

    def __init__(self, spec: mujoco.MjSpec, robot: Robot):
        self.spec, self.robot = spec, robot
        self.names: dict[tuple, str] = {}

    def add(self, link: str, mesh: yourdfpy.Mesh, max_faces: int = MUJOCO_MAX_FACES) -> str:
        """Returns the spec's name for the mesh, adding it on first use."""
        scale = np.ones(3) * (1.0 if mesh.scale is None else np.asarray(mesh.scale, dtype=float))
        key = (mesh.filename, *scale.tolist(), max_faces)
        if key in self.names:
            return self.names[key]
        path = self.robot.mesh_paths[mesh.filename]
        name = f"mesh{len(self.names)}_{path.stem}"
        self.names[key] = name
        suffix = path.suffix.lower()
        faces = _binary_stl_faces(path) if suffix == ".stl" else None
        ascii_stl = suffix == ".stl" and faces is None
        if suffix in MUJOCO_MESH_FORMATS and not ascii_stl and (faces or 0) <= max_faces:
            self.spec.add_mesh(name=name, file=str(path), scale=scale, inertia=MESH_INERTIA)
            return name
        try:
            loaded = trimesh.load(str(path), force="mesh")
            kind = "ASCII STL" if ascii_stl else path.suffix
            message = f"uses {kind} mesh '{path.name}'; converted to binary STL"
            repair = f"{kind} meshes converted to binary STL"
            if len(loaded.faces) > max_faces:
                message = f"uses mesh '{path.name}' of {len(loaded.faces):,} faces; decimated"
                repair = f"meshes over {max_faces:,} faces decimated to that"
                loaded.merge_vertices()  # decimation needs shared vertices (DAE has none)
                loaded = loaded.simplify_quadric_decimation(face_count=max_faces)
            data = loaded.export(file_type="stl")
        except Exception as err:
            raise UrdfError(
                self.robot.path, f"link '{link}' uses mesh '{path}', which cannot be read: {err}"
            ) from None
        warnings.warn(
            UrdfWarning(f"{self.robot.path}: link '{link}' {message}", repair, path.name),
            stacklevel=2,
        )
        self.spec.assets = {**self.spec.assets, f"{name}.stl": data}
        self.spec.add_mesh(name=name, file=f"{name}.stl", scale=scale, inertia=MESH_INERTIA)
        return name


def _binary_stl_faces(path: Path) -> int | None:
    """The triangle count of a binary STL, None for an ASCII one: a binary STL is an 80-byte
    header, a triangle count n and 50 bytes per triangle (an ASCII STL starts with `solid`,
    but so may a binary header, hence the size check)."""
    with path.open("rb") as file:
        head = file.read(84)
    if len(head) < 84:
        return None
    count = int.from_bytes(head[80:84], "little")
    return count if path.stat().st_size == 84 + 50 * count else None


def _urdf_damping(joint: yourdfpy.Joint) -> float:
    return float(joint.dynamics.damping or 0.0) if joint.dynamics is not None else 0.0


def _origin(matrix: np.ndarray | None) -> np.ndarray:
    return np.eye(4) if matrix is None else np.asarray(matrix, dtype=float)


def _quat(rotation: np.ndarray) -> np.ndarray:
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, np.ascontiguousarray(rotation, dtype=float).reshape(9))
    return quat
