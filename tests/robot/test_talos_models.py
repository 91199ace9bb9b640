"""Talos's generated URDF and MJCF: up to date, the same robot in Pinocchio and MuJoCo, and
the same robot as example-robot-data's Talos (legs mapped, upper body lumped)."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import mujoco
import numpy as np
import pinocchio as pin
import pytest

from rh2_sim.plant import add_joint_drive
from rh2_sim.robot import FLOOR_NAME, JOINT_NAMES, ROOT_JOINT_NAME, load_actuators
from rh2_sim.robot.generate import generated_files, stale_files
from rh2_sim.robot.talos import talos_description, talos_joint_name
from rh2_sim.robot.talos_generate import (
    TALOS_ACTUATORS_PATH,
    TALOS_MJCF_PATH,
    TALOS_SCENE_PATH,
    TALOS_URDF_PATH,
)
from rh2_sim.robot.talos_source import talos_source
from tests.robot.frames import (
    COM_TOL_M,
    MASS_TOL_KG,
    POSE_TOL_M,
    ROT_TOL,
    assert_frames_agree,
    assert_mass_and_com_agree,
    assert_only_soles_touch_the_floor,
    random_configs,
)

N_CONFIGS = 100
FRAMES = ("trunk", "left_foot", "right_foot", "left_sole", "right_sole")
GAITS = Path(__file__).resolve().parents[2] / "gaits"
SOLE_LINK = {"left_sole": "left_sole_link", "right_sole": "right_sole_link"}


@pytest.fixture(scope="module")
def mj_model() -> mujoco.MjModel:
    return mujoco.MjModel.from_xml_path(str(TALOS_SCENE_PATH))


@pytest.fixture(scope="module")
def pin_model() -> pin.Model:
    return pin.buildModelFromUrdf(str(TALOS_URDF_PATH), pin.JointModelFreeFlyer())


@pytest.fixture(scope="module")
def full_model() -> pin.Model:
    """example-robot-data's whole Talos (32 joints), as installed."""
    return pin.buildModelFromUrdf(str(talos_source().urdf_path), pin.JointModelFreeFlyer())


def test_source_is_the_installed_package():
    source = talos_source()
    assert "example-robot-data" in str(source.urdf_path)
    assert source.urdf_path.is_file() and source.srdf_path.is_file()


def test_committed_files_are_generated():
    files = generated_files(add_joint_drive, "talos")
    assert set(files) == {TALOS_URDF_PATH, TALOS_MJCF_PATH, TALOS_SCENE_PATH,
                          TALOS_MJCF_PATH.parent / "README.md"}
    for path, text in files.items():
        assert path.read_text() == text, f"{path} is stale: run scripts/generate_models.py"
    assert stale_files(add_joint_drive, "talos") == []


def test_mjcf_essentials(mj_model):
    assert '<compiler angle="radian"/>' in TALOS_MJCF_PATH.read_text()
    actuators = load_actuators(TALOS_ACTUATORS_PATH)
    m = mj_model
    assert m.joint(ROOT_JOINT_NAME).type == mujoco.mjtJoint.mjJNT_FREE
    for name in JOINT_NAMES:
        assert m.joint(f"{name}_rotor").type == mujoco.mjtJoint.mjJNT_HINGE
        assert m.actuator(f"{name}_motor").dyntype == mujoco.mjtDyn.mjDYN_DCMOTOR
        stiffness = m.tendon_stiffness[m.tendon(f"{name}_spring").id]
        assert stiffness == actuators[name].params.stiffness_nm_per_rad
    limits = {j.name: (j.lower_rad, j.upper_rad) for j in talos_description().joints}
    for name in JOINT_NAMES:
        np.testing.assert_array_equal(m.joint(name).range, limits[name])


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


def test_frames_agree_at_random_configurations(mj_model, pin_model):
    assert tuple(pin_model.names[2:]) == JOINT_NAMES
    configs = random_configs(pin_model, np.random.default_rng(5), N_CONFIGS)
    assert_frames_agree(mj_model, pin_model, FRAMES, configs)


def _full_q(full_model, q):
    """example-robot-data's configuration: base and legs from ``q`` (ours), upper body at
    the SRDF's half_sitting."""
    out = pin.neutral(full_model)
    for name, value in talos_source().half_sitting_rad.items():
        out[full_model.joints[full_model.getJointId(name)].idx_q] = value
    out[:7] = q[:7]
    for k, name in enumerate(JOINT_NAMES):
        out[full_model.joints[full_model.getJointId(talos_joint_name(name))].idx_q] = q[7 + k]
    return out


def test_soles_and_com_are_talos_ones(pin_model, full_model):
    """Against example-robot-data's full Talos with its upper body at half_sitting: sole
    poses, total mass and whole-body CoM agree at random leg configurations."""
    assert pin.computeTotalMass(pin_model) == pytest.approx(pin.computeTotalMass(full_model),
                                                            abs=MASS_TOL_KG)
    data, full_data = pin_model.createData(), full_model.createData()
    for q in random_configs(pin_model, np.random.default_rng(11), 30):
        qf = _full_q(full_model, q)
        pin.framesForwardKinematics(pin_model, data, q)
        pin.framesForwardKinematics(full_model, full_data, qf)
        for ours, theirs in SOLE_LINK.items():
            a = data.oMf[pin_model.getFrameId(ours)]
            b = full_data.oMf[full_model.getFrameId(theirs)]
            np.testing.assert_allclose(a.translation, b.translation, atol=POSE_TOL_M)
            np.testing.assert_allclose(a.rotation, b.rotation, atol=ROT_TOL)
        np.testing.assert_allclose(pin.centerOfMass(pin_model, data, q),
                                   pin.centerOfMass(full_model, full_data, qf), atol=COM_TOL_M)


def test_mass_and_com_agree(mj_model, pin_model):
    configs = random_configs(pin_model, np.random.default_rng(7), 20)
    assert_mass_and_com_agree(mj_model, pin_model, configs)

def test_only_soles_can_touch_the_floor(mj_model):
    assert_only_soles_touch_the_floor(mj_model, FLOOR_NAME)

def test_soles_are_the_srdf_feet(mj_model):
    length, width, ankle = talos_source().foot_size_m
    for side in ("left", "right"):
        np.testing.assert_allclose(2.0 * mj_model.geom(f"{side}_sole").size[:2],
                                   [length, width], rtol=1e-15)
        sole = next(f for f in talos_description().frames if f.name == f"{side}_sole")
        assert sole.position_m == (0.0, 0.0, -ankle)


def test_placo_loads_it_as_a_humanoid():
    from rh2_sim.planning import HumanoidModel, load_scenario

    robot = HumanoidModel(load_scenario(GAITS / "talos_step.toml").robot)
    assert robot.mass_kg == pytest.approx(talos_description().total_mass_kg, abs=MASS_TOL_KG)
    names = list(robot.placo_robot.model.names)
    for frame in FRAMES:
        assert robot.placo_robot.model.existFrame(frame), frame
    assert names[2:] == list(JOINT_NAMES)
