"""The MuJoCo model builder: compiles, actuators, keyframe, sensors, meshes, standing."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
import trimesh

from mademos import Robot
from mademos.envs.builder import HOME, BuilderConfig, build_model
from mademos.robot.urdf import UrdfWarning
from tests.conftest import INERTIAL, urdf_text

ROBOTS = ["quadruped", "humanoid", "quadruped_arm"]


@pytest.mark.parametrize("name", ROBOTS)
def test_model_has_one_position_actuator_per_motor(name):
    robot = Robot.bundled(name)
    model = build_model(robot)
    assert model.nu == robot.num_motors
    assert model.njnt == robot.num_motors + 1  # plus the free base
    assert model.jnt_type[0] == mujoco.mjtJoint.mjJNT_FREE
    for index, motor in enumerate(robot.motors):
        assert model.actuator(index).name == motor
        assert model.actuator_gainprm[index, 0] == 40.0  # kp
        assert model.actuator_biasprm[index, 1] == -40.0
        assert model.actuator_biasprm[index, 2] == -1.0  # kd
        joint = model.joint(motor)
        assert tuple(joint.range) == (robot.joints[motor].lower, robot.joints[motor].upper)
        assert model.actuator_forcerange[index, 1] == robot.joints[motor].effort


def test_gains_come_from_config():
    model = build_model(Robot.bundled("quadruped"), BuilderConfig(kp=20.0, kd=0.5))
    assert model.actuator_gainprm[0, 0] == 20.0 and model.actuator_biasprm[0, 2] == -0.5


@pytest.mark.parametrize("name", ROBOTS)
def test_home_keyframe_is_the_standing_pose(name):
    robot = Robot.bundled(name)
    model = build_model(robot)
    key = model.key(HOME)
    assert key.id == 0
    np.testing.assert_allclose(key.qpos[7:], robot.default_pose)
    np.testing.assert_allclose(key.ctrl, robot.default_pose)
    np.testing.assert_allclose(key.qpos[3:7], [1, 0, 0, 0])
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, 0)
    mujoco.mj_forward(model, data)
    assert data.ncon == 0  # just above the ground, nothing penetrates


@pytest.mark.parametrize("name", ROBOTS)
def test_robot_stands_five_seconds_under_zero_action(name):
    robot = Robot.bundled(name)
    model = build_model(robot)
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, 0)
    start = data.qpos[:3].copy()
    for _ in range(round(5.0 / model.opt.timestep)):
        mujoco.mj_step(model, data)
    upright = data.xmat[1].reshape(3, 3)[2, 2]
    assert upright > 0.95
    assert data.qpos[2] > 0.8 * start[2]
    assert np.linalg.norm(data.qpos[:2] - start[:2]) < 0.1


def test_solver_iterations_come_from_config_with_mujocos_defaults():
    robot = Robot.bundled("quadruped")
    default, fewer = build_model(robot), build_model(robot, BuilderConfig(solver_iterations=4))
    empty = mujoco.MjModel.from_xml_string("<mujoco/>")
    assert (default.opt.iterations, default.opt.ls_iterations) == (
        empty.opt.iterations,
        empty.opt.ls_iterations,
    )
    assert fewer.opt.iterations == 4


def test_with_feet_contact_only_the_feet_touch_the_ground():
    robot = Robot.bundled("humanoid")
    model = build_model(robot, BuilderConfig(ground_contact="feet"))
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, 0)
    data.qpos[2] = 0.0  # the whole body sunk into the ground: only the feet collide
    mujoco.mj_forward(model, data)
    touching = {
        model.body(model.geom_bodyid[c.geom[i]]).name
        for c in data.contact[: data.ncon]
        for i in (0, 1)
    }
    assert data.ncon > 0 and touching - {"world"} == set(robot.feet)
    with pytest.raises(ValueError, match="ground_contact must be one of all, feet"):
        BuilderConfig(ground_contact="hands")


def test_contacts_are_robot_ground_only_by_default():
    robot = Robot.bundled("humanoid")
    model = build_model(robot)
    data = mujoco.MjData(model)
    # fold the arms into the torso: with self-collision off nothing but the ground collides
    mujoco.mj_resetDataKeyframe(model, data, 0)
    data.qpos[7 + robot.motors.index("left_shoulder_roll")] = -0.3
    data.qpos[2] += 0.2
    mujoco.mj_forward(model, data)
    assert data.ncon == 0
    selfish = build_model(robot, BuilderConfig(self_collision=True))
    data = mujoco.MjData(selfish)
    mujoco.mj_resetDataKeyframe(selfish, data, 0)
    data.qpos[7 + robot.motors.index("left_shoulder_roll")] = -0.3
    data.qpos[2] += 0.2
    mujoco.mj_forward(selfish, data)
    assert data.ncon > 0


def test_sensors_for_base_torques_and_ground_contacts():
    robot = Robot.bundled("quadruped")
    model = build_model(robot)
    names = [model.sensor(i).name for i in range(model.nsensor)]
    assert names[:3] == ["base_quat", "base_gyro", "base_linvel"]
    assert names[3 : 3 + robot.num_motors] == [f"torque_{m}" for m in robot.motors]
    for foot in robot.feet:
        assert f"contact_{foot}" in names
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, 0)
    for _ in range(100):
        mujoco.mj_step(model, data)
    feet = [data.sensor(f"contact_{foot}").data[0] for foot in robot.feet]
    assert all(count > 0 for count in feet)
    assert data.sensor("contact_trunk").data[0] == 0
    # the torque sensors read the force each actuator applied, clipped to its effort
    data.ctrl[:] = model.actuator_ctrlrange[:, 1]  # far from the pose: some motors saturate
    mujoco.mj_step(model, data)
    torques = np.array([data.sensor(f"torque_{m}").data[0] for m in robot.motors])
    np.testing.assert_array_equal(torques, data.actuator_force)
    assert np.abs(torques).max() == robot.joints[robot.motors[0]].effort


def test_third_party_urdf_with_package_meshes(tmp_path):
    package = tmp_path / "src" / "acme_description"
    (package / "meshes").mkdir(parents=True)
    (package / "urdf").mkdir()
    (package / "package.xml").write_text("<package><name>acme_description</name></package>")
    box = trimesh.creation.box(extents=[0.3, 0.2, 0.1])
    box.export(package / "meshes" / "trunk.stl")
    trimesh.creation.capsule(radius=0.02, height=0.2).export(package / "meshes" / "thigh.obj")
    trimesh.creation.icosphere(radius=0.03).export(package / "meshes" / "foot.dae")

    def mesh_link(filename, scale="1 1 1"):
        return INERTIAL.format(mass=1.0, i=0.01) + (
            f'<collision><geometry><mesh filename="package://acme_description/meshes/{filename}" '
            f'scale="{scale}"/></geometry></collision>'
        )

    text = urdf_text(
        [
            ("FL_hip", "revolute", "trunk", "FL_thigh"),
            ("FL_knee", "revolute", "FL_thigh", "FL_foot"),
        ],
        link_xml={
            "trunk": mesh_link("trunk.stl"),
            "FL_thigh": mesh_link("thigh.obj"),
            "FL_foot": mesh_link("foot.dae", "2 2 2"),
        },
    )
    path = package / "urdf" / "acme.urdf"
    path.write_text(text)
    robot = Robot.from_urdf(path)
    with pytest.warns(UrdfWarning, match="converted to binary STL"):
        model = build_model(robot)
    assert model.nmesh == 3 and model.nu == 2
    # the base height is derived so that the lowest point (the scaled foot sphere) touches z=0
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, 0)
    mujoco.mj_forward(model, data)
    foot = model.body("FL_foot").id
    assert data.xpos[foot, 2] == pytest.approx(0.06 + 0.002, abs=2e-3)


def test_a_mimic_joint_follows_its_leader_without_an_actuator(write_urdf):
    from tests.robot.test_robot import gripper

    robot = Robot.from_urdf(write_urdf(gripper(multiplier=-2.0, offset=0.01)))
    model = build_model(robot)
    assert model.nu == robot.num_motors == 3
    assert model.njnt == 1 + 4  # the mimic joint is still a joint
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, 0)
    leader = model.jnt_qposadr[model.joint("left_finger_joint").id]
    mimic = model.jnt_qposadr[model.joint("right_finger_joint").id]
    assert data.qpos[mimic] == pytest.approx(0.01)  # home: -2 * 0 + 0.01
    model.opt.gravity[:] = 0  # only the actuator and the equality move the fingers
    data.ctrl[model.actuator("left_finger_joint").id] = 0.2
    for _ in range(400):
        mujoco.mj_step(model, data)
    assert data.qpos[leader] > 0.1  # it moved, and the mimic went the other way, twice as far
    assert data.qpos[mimic] == pytest.approx(-2.0 * data.qpos[leader] + 0.01, abs=2e-3)


def test_an_ascii_stl_mesh_is_converted_with_a_warning(write_urdf, tmp_path):
    mesh = tmp_path / "meshes" / "shin.stl"
    mesh.parent.mkdir()
    trimesh.creation.box(extents=[0.05, 0.05, 0.2]).export(mesh, file_type="stl_ascii")
    assert mesh.read_bytes().startswith(b"solid")
    shin = INERTIAL.format(mass=1.0, i=0.01) + (
        '<collision><geometry><mesh filename="meshes/shin.stl"/></geometry></collision>'
    )
    text = urdf_text(
        [("hip", "revolute", "base", "thigh"), ("knee", "revolute", "thigh", "shin")],
        link_xml={"shin": shin},
    )
    robot = Robot.from_urdf(write_urdf(text))
    with pytest.warns(UrdfWarning, match="link 'shin' uses ASCII STL mesh 'shin.stl'"):
        model = build_model(robot)
    assert model.nmesh == 1
    np.testing.assert_allclose(
        model.geom_aabb[model.geom("shin_collision_0").id, 3:], [0.025, 0.025, 0.1]
    )


def test_a_binary_stl_whose_header_starts_with_solid_is_read_as_it_is(write_urdf, tmp_path):
    import warnings

    mesh = tmp_path / "shin.stl"
    data = trimesh.creation.box(extents=[0.05, 0.05, 0.2]).export(file_type="stl")
    mesh.write_bytes(b"solid but binary".ljust(80) + data[80:])
    shin = INERTIAL.format(mass=1.0, i=0.01) + (
        '<collision><geometry><mesh filename="shin.stl"/></geometry></collision>'
    )
    robot = Robot.from_urdf(
        write_urdf([("hip", "revolute", "base", "shin")], link_xml={"shin": shin})
    )
    with warnings.catch_warnings():
        warnings.simplefilter("error", UrdfWarning)
        assert build_model(robot).nmesh == 1


def test_a_mesh_whose_faces_enclose_no_volume_builds(write_urdf, tmp_path):
    """MuJoCo refuses such a mesh's volume (a real one: alex_description's nub.obj); the URDF
    gives the inertia, so the mesh's surface is used."""
    corners = trimesh.creation.box(extents=[0.1, 0.1, 0.1]).vertices
    obj = "".join(f"v {x} {y} {z}\n" for x, y, z in corners) + "f 1 2 3\n"
    (tmp_path / "shell.obj").write_text(obj)
    link = INERTIAL.format(mass=0.1, i=1e-4) + (
        '<collision><geometry><mesh filename="shell.obj"/></geometry></collision>'
    )
    text = urdf_text([("hip", "revolute", "base", "shell")], link_xml={"shell": link})
    assert build_model(Robot.from_urdf(write_urdf(text))).nmesh == 1
