"""Generated URDF and MJCF: up to date, and the same robot in Pinocchio and MuJoCo."""

from __future__ import annotations

import itertools

import mujoco
import numpy as np

from rh2_sim.robot import (
    FLOOR_NAME,
    JOINT_NAMES,
    MJCF_PATH,
    ROOT_JOINT_NAME,
    load_actuators,
    rh2_description,
)
from tests.robot.frames import (
    assert_frames_agree,
    assert_mass_and_com_agree,
    assert_only_soles_touch_the_floor,
    mj_qpos,
    random_configs,
)

N_CONFIGS = 100
FRAMES = ("trunk", "left_foot", "right_foot", "left_sole", "right_sole")


def test_committed_files_are_generated(generated_files):
    for path, text in generated_files.items():
        assert path.read_text() == text, f"{path} is stale: run scripts/generate_models.py"


def test_mjcf_essentials(mj_model):
    assert '<compiler angle="radian"/>' in MJCF_PATH.read_text()
    actuators = load_actuators()
    m = mj_model
    assert m.joint(ROOT_JOINT_NAME).type == mujoco.mjtJoint.mjJNT_FREE
    for name in JOINT_NAMES:
        assert m.joint(name).type == mujoco.mjtJoint.mjJNT_HINGE
        assert m.joint(f"{name}_rotor").type == mujoco.mjtJoint.mjJNT_HINGE
        assert m.actuator(f"{name}_motor").dyntype == mujoco.mjtDyn.mjDYN_DCMOTOR
        stiffness = m.tendon_stiffness[m.tendon(f"{name}_spring").id]
        assert stiffness == actuators[name].params.stiffness_nm_per_rad
    limits = {j.name: (j.lower_rad, j.upper_rad) for j in rh2_description().joints}
    for name in JOINT_NAMES:
        np.testing.assert_array_equal(m.joint(name).range, limits[name])


def test_frames_agree_at_random_configurations(mj_model, pin_model):
    assert tuple(pin_model.names[2:]) == JOINT_NAMES
    configs = random_configs(pin_model, np.random.default_rng(5), N_CONFIGS)
    assert_frames_agree(mj_model, pin_model, FRAMES, configs)


def test_mass_and_com_agree(mj_model, pin_model):
    configs = itertools.islice(random_configs(pin_model, np.random.default_rng(7), N_CONFIGS), 20)
    assert_mass_and_com_agree(mj_model, pin_model, configs)

def test_only_soles_can_touch_the_floor(mj_model):
    assert_only_soles_touch_the_floor(mj_model, FLOOR_NAME)

def test_trunk_clears_the_thighs(mj_model, pin_model):
    """The trunk's solids cannot reach a thigh anywhere in the joint ranges (they never
    collide anyway: this guards the visual shape, a pitfall of docs/paper-readings.md §16)."""
    m, d = mj_model, mujoco.MjData(mj_model)
    trunk = [g for g in range(m.ngeom) if m.geom_bodyid[g] == m.body("trunk").id]
    thighs = [m.geom(f"{s}_thigh_visual0").id for s in ("left", "right")]
    rng = np.random.default_rng(3)
    fromto = np.zeros(6)
    for q in itertools.islice(random_configs(pin_model, rng, N_CONFIGS), 50):
        d.qpos[:] = mj_qpos(m, q)
        mujoco.mj_kinematics(m, d)
        for a, b in itertools.product(trunk, thighs):
            assert mujoco.mj_geomDistance(m, d, a, b, 1.0, fromto) > 0.0
