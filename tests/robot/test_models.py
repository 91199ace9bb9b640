"""Generated URDF and MJCF of every registered robot: up to date, and the same robot in
Pinocchio and MuJoCo; RH-2's visual solids clear each other; Talos's files are the same
robot as example-robot-data's Talos (legs mapped, upper body lumped)."""

from __future__ import annotations

import itertools
import xml.etree.ElementTree as ET

import mujoco
import numpy as np
import pinocchio as pin
import pytest

from rh2_sim.plant import add_joint_drive
from rh2_sim.robot import FLOOR_NAME, ROOT_JOINT_NAME, load_actuators, robot_entry
from rh2_sim.robot.generate import generated_files, stale_files
from rh2_sim.robot.talos import talos_description, talos_joint_name
from rh2_sim.robot.talos_source import talos_source
from tests.robot.frames import (
    COM_TOL_M,
    MASS_TOL_KG,
    POSE_TOL_M,
    ROT_TOL,
    assert_frames_agree,
    assert_mass_and_com_agree,
    assert_only_soles_touch_the_floor,
    mj_qpos,
    random_configs,
)

N_CONFIGS = 100
FRAMES = ("trunk", "left_foot", "right_foot", "left_sole", "right_sole")
SOLE_LINK = {"left_sole": "left_sole_link", "right_sole": "right_sole_link"}


def test_committed_files_are_generated(robot):
    files = generated_files(add_joint_drive, robot.name)
    assert set(files) == {robot.urdf_path, robot.mjcf_path, robot.scene_path,
                          robot.folder / "README.md"}
    for path, text in files.items():
        assert path.read_text() == text, f"{path} is stale: run scripts/generate_models.py"
    assert stale_files(add_joint_drive, robot.name) == []


def test_mjcf_essentials(robot, robot_mj_model):
    assert '<compiler angle="radian"/>' in robot.mjcf_path.read_text()
    actuators = load_actuators(robot.actuators_path)
    m = robot_mj_model
    assert m.joint(ROOT_JOINT_NAME).type == mujoco.mjtJoint.mjJNT_FREE
    for name in robot.joint_names:
        assert m.joint(name).type == mujoco.mjtJoint.mjJNT_HINGE
        assert m.joint(f"{name}_rotor").type == mujoco.mjtJoint.mjJNT_HINGE
        assert m.actuator(f"{name}_motor").dyntype == mujoco.mjtDyn.mjDYN_DCMOTOR
        stiffness = m.tendon_stiffness[m.tendon(f"{name}_spring").id]
        assert stiffness == actuators[name].params.stiffness_nm_per_rad
    limits = {j.name: (j.lower_rad, j.upper_rad) for j in robot.description().joints}
    for name in robot.joint_names:
        np.testing.assert_array_equal(m.joint(name).range, limits[name])


def test_frames_agree_at_random_configurations(robot, robot_mj_model, robot_pin_model):
    assert tuple(robot_pin_model.names[2:]) == robot.joint_names
    configs = random_configs(robot_pin_model, np.random.default_rng(5), N_CONFIGS)
    assert_frames_agree(robot_mj_model, robot_pin_model, FRAMES, configs)


def test_mass_and_com_agree(robot_mj_model, robot_pin_model):
    configs = itertools.islice(random_configs(robot_pin_model, np.random.default_rng(7),
                                              N_CONFIGS), 20)
    assert_mass_and_com_agree(robot_mj_model, robot_pin_model, configs)


def test_only_soles_can_touch_the_floor(robot_mj_model):
    assert_only_soles_touch_the_floor(robot_mj_model, FLOOR_NAME)


def test_placo_loads_it_as_a_humanoid(robot):
    from rh2_sim.planning import HumanoidModel
    from rh2_sim.planning.robot_gaits import walk_scenario

    humanoid = HumanoidModel(walk_scenario(robot.name).robot)
    assert humanoid.mass_kg == pytest.approx(robot.description().total_mass_kg,
                                             abs=MASS_TOL_KG)
    names = list(humanoid.placo_robot.model.names)
    for frame in FRAMES:
        assert humanoid.placo_robot.model.existFrame(frame), frame
    assert names[2:] == list(robot.joint_names)


# -- RH-2 only: its visual solids --

def test_trunk_clears_the_thighs(mj_model, pin_model):
    """The trunk's solids cannot reach a thigh anywhere in the joint ranges (they never
    collide anyway: this guards the visual shape, a pitfall of docs/paper-readings.md §16)."""
    m, d = mj_model, mujoco.MjData(mj_model)
    trunk = [g for g in range(m.ngeom) if m.geom_bodyid[g] == m.body("trunk").id]
    thighs = [m.geom(f"{s}_thigh_visual0").id for s in ("left", "right")]
    rng = np.random.default_rng(3)
    fromto = np.zeros(6)
    for q in itertools.islice(random_configs(pin_model, rng, N_CONFIGS), 50):
        d.qpos[:] = mj_qpos(m, q, pin_model.names[2:])
        mujoco.mj_kinematics(m, d)
        for a, b in itertools.product(trunk, thighs):
            assert mujoco.mj_geomDistance(m, d, a, b, 1.0, fromto) > 0.0


# -- Talos only: the same robot as example-robot-data's --

@pytest.fixture(scope="module")
def talos_pin_model() -> pin.Model:
    return pin.buildModelFromUrdf(str(robot_entry("talos").urdf_path),
                                  pin.JointModelFreeFlyer())


@pytest.fixture(scope="module")
def full_model() -> pin.Model:
    """example-robot-data's whole Talos (32 joints), as installed."""
    return pin.buildModelFromUrdf(str(talos_source().urdf_path), pin.JointModelFreeFlyer())


def test_source_is_the_installed_package():
    source = talos_source()
    assert "example-robot-data" in str(source.urdf_path)
    assert source.urdf_path.is_file() and source.srdf_path.is_file()


def test_joints_map_talos_names_axes_and_limits():
    """Each of our joints is Talos's leg_{side}_{k}_joint with its axis and range."""
    root = ET.parse(talos_source().urdf_path).getroot()
    talos = {j.get("name"): j for j in root.findall("joint")}
    expected_axis = {"hip_yaw": "0 0 1", "hip_roll": "1 0 0", "hip_pitch": "0 1 0",
                     "knee": "0 1 0", "ankle_pitch": "0 1 0", "ankle_roll": "1 0 0"}
    for joint in talos_description().joints:
        el = talos[talos_joint_name(joint.name)]
        kind = joint.name.split("_", 1)[1]
        assert el.find("axis").get("xyz") == expected_axis[kind]
        assert joint.axis == tuple(float(v) for v in expected_axis[kind].split())
        limit = el.find("limit")
        assert (joint.lower_rad, joint.upper_rad) == (float(limit.get("lower")),
                                                      float(limit.get("upper")))


def _full_q(full_model, q, joint_names):
    """example-robot-data's configuration: base and legs from ``q`` (ours, joints
    ``joint_names``), upper body at the SRDF's half_sitting."""
    out = pin.neutral(full_model)
    for name, value in talos_source().half_sitting_rad.items():
        out[full_model.joints[full_model.getJointId(name)].idx_q] = value
    out[:7] = q[:7]
    for k, name in enumerate(joint_names):
        out[full_model.joints[full_model.getJointId(talos_joint_name(name))].idx_q] = q[7 + k]
    return out


def test_soles_and_com_are_talos_ones(talos_pin_model, full_model):
    """Against example-robot-data's full Talos with its upper body at half_sitting: sole
    poses, total mass and whole-body CoM agree at random leg configurations."""
    pin_model = talos_pin_model
    assert pin.computeTotalMass(pin_model) == pytest.approx(pin.computeTotalMass(full_model),
                                                            abs=MASS_TOL_KG)
    data, full_data = pin_model.createData(), full_model.createData()
    for q in random_configs(pin_model, np.random.default_rng(11), 30):
        qf = _full_q(full_model, q, pin_model.names[2:])
        pin.framesForwardKinematics(pin_model, data, q)
        pin.framesForwardKinematics(full_model, full_data, qf)
        for ours, theirs in SOLE_LINK.items():
            a = data.oMf[pin_model.getFrameId(ours)]
            b = full_data.oMf[full_model.getFrameId(theirs)]
            np.testing.assert_allclose(a.translation, b.translation, atol=POSE_TOL_M)
            np.testing.assert_allclose(a.rotation, b.rotation, atol=ROT_TOL)
        np.testing.assert_allclose(pin.centerOfMass(pin_model, data, q),
                                   pin.centerOfMass(full_model, full_data, qf), atol=COM_TOL_M)


def test_soles_are_the_srdf_feet():
    m = mujoco.MjModel.from_xml_path(str(robot_entry("talos").scene_path))
    length, width, ankle = talos_source().foot_size_m
    for side in ("left", "right"):
        np.testing.assert_allclose(2.0 * m.geom(f"{side}_sole").size[:2],
                                   [length, width], rtol=1e-15)
        sole = next(f for f in talos_description().frames if f.name == f"{side}_sole")
        assert sole.position_m == (0.0, 0.0, -ankle)
