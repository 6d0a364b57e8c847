"""Bad URDFs give one clear error naming the file and the element; repairable ones warn."""

from __future__ import annotations

import numpy as np
import pytest

from mademos import Robot, UrdfError
from mademos.robot.urdf import UrdfWarning
from tests.conftest import urdf_text

R = "revolute"
LEG = [("hip", R, "base", "thigh"), ("knee", R, "thigh", "shin")]


def raises(path, *fragments):
    with pytest.raises(UrdfError) as info:
        Robot.from_urdf(path)
    message = str(info.value)
    assert str(path) in message
    for fragment in fragments:
        assert fragment in message
    return message


def test_missing_file(tmp_path):
    raises(tmp_path / "absent.urdf", "no such file")


def test_malformed_xml(write_urdf):
    raises(write_urdf('<robot name="x"><link name="a"></robot>'), "malformed XML")


def test_not_a_robot(write_urdf):
    raises(write_urdf("<mujoco/>"), "<mujoco>", "<robot>")


def test_joint_with_missing_child_link(write_urdf):
    text = urdf_text(LEG, links=["base", "thigh"])
    raises(write_urdf(text), "joint 'knee'", "child link 'shin'", "does not exist")


def test_joint_with_missing_parent_link(write_urdf):
    text = urdf_text([("hip", R, "ghost", "thigh")], links=["base", "thigh"])
    raises(write_urdf(text), "joint 'hip'", "parent link 'ghost'")


def test_cycle(write_urdf):
    text = urdf_text([("a", R, "base", "l1"), ("b", R, "l1", "l2"), ("c", R, "l2", "l1b")])
    text = text.replace('<child link="l1b"/>', '<child link="base"/>').replace(
        '<link name="l1b">', '<link name="spare">'
    )
    raises(write_urdf(text), "cycle")


def test_link_with_two_parents(write_urdf):
    text = urdf_text([("a", R, "base", "l1"), ("b", R, "base", "l2"), ("c", R, "l2", "l1x")])
    text = text.replace('<child link="l1x"/>', '<child link="l1"/>')
    raises(write_urdf(text), "link 'l1' is the child of two joints")


def test_no_actuated_joints(write_urdf):
    raises(write_urdf([("mount", "fixed", "base", "camera")]), "no actuated joints")


def test_unknown_joint_type(write_urdf):
    raises(write_urdf([("hip", "spherical", "base", "thigh")]), "joint 'hip'", "unknown type")


def test_missing_mesh(write_urdf):
    mesh = '<collision><geometry><mesh filename="package://pkg/meshes/shin.stl"/></geometry></collision>'
    text = urdf_text(
        LEG,
        link_xml={
            "shin": '<inertial><mass value="1"/><inertia ixx="0.01" ixy="0" '
            'ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>' + mesh
        },
    )
    raises(write_urdf(text), "link 'shin'", "package://pkg/meshes/shin.stl", "not found")


@pytest.mark.parametrize("use", ['name="&xxe;"', 'name="test">&xxe;<!-- -->'])
def test_external_entities_are_never_expanded(write_urdf, tmp_path, use):
    secret = tmp_path / "secret.txt"
    secret.write_text("do not read")
    text = (
        urdf_text(LEG)
        .replace(
            '<?xml version="1.0"?>',
            f'<?xml version="1.0"?>\n<!DOCTYPE robot [<!ENTITY xxe SYSTEM "file://{secret}">]>',
        )
        .replace('name="test">', use if use.endswith("-->") else use + ">")
    )
    message = raises(write_urdf(text), "entit")
    assert "do not read" not in message


def test_lower_limit_above_upper(write_urdf):
    text = urdf_text(LEG).replace('lower="-1" upper="1"', 'lower="1" upper="-1"', 1)
    raises(write_urdf(text), "joint 'hip'", "lower limit")


def test_bad_attribute_value(write_urdf):
    text = urdf_text(LEG).replace('effort="10"', 'effort="lots"', 1)
    raises(write_urdf(text), "cannot read element values")


def inertial_xml(mass, ixx, iyy, izz):
    return (
        f'<inertial><mass value="{mass}"/><inertia ixx="{ixx}" ixy="0" ixz="0" iyy="{iyy}" '
        f'iyz="0" izz="{izz}"/></inertial>'
    )


@pytest.mark.parametrize(
    "inertial",
    [inertial_xml(0, 0, 0, 0), inertial_xml(1, 1, 0.01, 0.01), inertial_xml(1, -0.01, 0.01, 0.01)],
    ids=["zero", "triangle-inequality", "negative"],
)
def test_invalid_inertia_is_repaired_with_a_warning(write_urdf, inertial):
    from mademos.envs.builder import build_model

    sphere = '<collision><geometry><sphere radius="0.05"/></geometry></collision>'
    robot = Robot.from_urdf(write_urdf(LEG, link_xml={"shin": inertial + sphere}))
    with pytest.warns(UrdfWarning, match="link 'shin'"):
        model = build_model(robot)
    assert model.nu == 2
    shin = model.body("shin").id
    moments = model.body_inertia[shin]
    assert model.body_mass[shin] > 0 and (moments > 0).all()
    assert moments.max() <= moments.sum() - moments.max() + 1e-12


TRANSMISSION = """
<transmission name="hip_transmission">
  <type>transmission_interface/SimpleTransmission</type>
  <joint name="hip">
    <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
  </joint>
  <actuator name="hip_motor"><mechanicalReduction>1</mechanicalReduction></actuator>
</transmission>
<gazebo reference="shin"><mu1>0.8</mu1><kp value="1000000.0"/></gazebo>
<gazebo><plugin name="control" filename="libgazebo_ros_control.so"/></gazebo>
"""


def test_transmission_and_gazebo_blocks_are_not_joints(write_urdf):
    robot = Robot.from_urdf(
        write_urdf(urdf_text(LEG).replace("</robot>", TRANSMISSION + "</robot>"))
    )
    assert robot.motors == ("hip", "knee")


def test_a_directory_is_named_as_one_with_the_urdfs_it_holds(tmp_path):
    (tmp_path / "urdf").mkdir()
    (tmp_path / "urdf" / "dog.urdf").write_text(urdf_text(LEG))
    raises(tmp_path, "is a directory", "urdf/dog.urdf")
    raises(tmp_path / "urdf", "is a directory", "dog.urdf")


def test_a_5000_link_chain_loads_as_one_branch(write_urdf):
    # deeper than Python's recursion limit: the tree walks must not recurse (about 0.6 s; a
    # quadratic check once took over a minute, which the suite's time would show)
    chain = [(f"j{i}", R, f"l{i}", f"l{i + 1}") for i in range(4999)]
    robot = Robot.from_urdf(write_urdf(chain))
    assert robot.num_motors == 4999 and list(robot.branches.values()) == [robot.motors]
    assert len(robot.tree_lines()) == 5000


def test_a_cycle_in_a_long_chain_is_named_briefly(write_urdf):
    chain = [(f"j{i}", R, f"l{i}", f"l{i + 1}") for i in range(3000)]
    back = '<joint name="back" type="fixed"><parent link="l2999"/><child link="l0"/></joint>'
    text = urdf_text(chain).replace("</robot>", back + "</robot>")
    message = raises(write_urdf(text), "cycle", "l0 -> l2999 -> l2998", "l1 -> l0", "3000 links")
    assert len(message) < 400


@pytest.mark.parametrize("kind", ["planar", "floating"])
def test_planar_and_floating_joints_are_refused_by_the_robot(write_urdf, kind):
    path = write_urdf([*LEG, ("slider", kind, "shin", "toe")])
    raises(path, "joint 'slider'", kind, "revolute, continuous, prismatic and fixed")


def test_an_empty_world_root_with_a_floating_or_fixed_joint_is_the_free_base(write_urdf):
    joints = [
        ("world_joint", "floating", "world", "footprint"),
        ("to_base", "fixed", "footprint", "base"),
    ]
    robot = Robot.from_urdf(write_urdf([*joints, *LEG], link_xml={"world": "", "footprint": ""}))
    assert robot.root == "base" and robot.motors == ("hip", "knee")
    assert robot.tree_lines()[0] == "base"


def test_a_root_link_named_world_with_a_body_is_refused(write_urdf):
    raises(write_urdf([("hip", R, "world", "thigh")]), "'world'", "rename")


def test_a_mimic_of_a_missing_joint_is_refused(write_urdf):
    text = urdf_text(LEG).replace(
        '<child link="shin"/>', '<child link="shin"/><mimic joint="ghost" multiplier="2"/>'
    )
    raises(write_urdf(text), "joint 'knee' mimics joint 'ghost'", "does not exist")


def test_a_small_valid_inertia_passes_unchanged_without_a_warning(write_urdf):
    import warnings

    from mademos.envs.builder import build_model

    sphere = '<collision><geometry><sphere radius="0.01"/></geometry></collision>'
    small = inertial_xml(0.02, 5e-7, 4e-7, 3e-7) + sphere
    robot = Robot.from_urdf(write_urdf(LEG, link_xml={"shin": small}))
    with warnings.catch_warnings():
        warnings.simplefilter("error", UrdfWarning)
        model = build_model(robot)
    shin = model.body("shin").id
    np.testing.assert_allclose(sorted(model.body_inertia[shin]), [3e-7, 4e-7, 5e-7], rtol=1e-12)
    assert model.body_mass[shin] == 0.02


def test_package_meshes_are_found_from_a_relative_urdf_path(tmp_path, monkeypatch):
    package = tmp_path / "acme"
    (package / "urdf").mkdir(parents=True)
    (package / "meshes").mkdir()
    (package / "meshes" / "shin.stl").write_bytes(b"")
    mesh = '<collision><geometry><mesh filename="package://acme/meshes/shin.stl"/></geometry></collision>'
    text = urdf_text(LEG, link_xml={"shin": inertial_xml(1, 0.01, 0.01, 0.01) + mesh})
    (package / "urdf" / "robot.urdf").write_text(text)
    monkeypatch.chdir(package)
    robot = Robot.from_urdf("urdf/robot.urdf")
    assert robot.mesh_paths["package://acme/meshes/shin.stl"] == package / "meshes" / "shin.stl"
