"""Shared fixtures: the generated models, loaded once per test session."""

from __future__ import annotations

from pathlib import Path

import mujoco
import pinocchio as pin
import pytest

from rh2_sim.robot import SCENE_PATH, URDF_PATH


@pytest.fixture(scope="session")
def generated_files() -> dict[Path, str]:
    """What ``scripts/generate_models.py`` would write: path → text."""
    from rh2_sim.plant import add_joint_drive
    from rh2_sim.robot.generate import generated_files as generate

    return generate(add_joint_drive)


@pytest.fixture(scope="session")
def mj_model() -> mujoco.MjModel:
    """The generated scene: floor and light including ``rh2.xml``."""
    return mujoco.MjModel.from_xml_path(str(SCENE_PATH))


@pytest.fixture(scope="session")
def pin_model() -> pin.Model:
    return pin.buildModelFromUrdf(str(URDF_PATH), pin.JointModelFreeFlyer())
