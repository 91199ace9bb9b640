"""Shared fixtures: the generated models, loaded once per test session.

``robot`` runs a test once per registered robot (:data:`rh2_sim.robot.ROBOTS`);
``robot_mj_model`` and ``robot_pin_model`` are that robot's generated scene (MuJoCo) and
URDF (Pinocchio). ``mj_model`` and ``pin_model`` are RH-2's, for the
tests of what only RH-2 has (its Python geometry, its visual solids).
"""

from __future__ import annotations

import mujoco
import pinocchio as pin
import pytest

from rh2_sim.robot import ROBOT_NAMES, SCENE_PATH, URDF_PATH, RobotEntry, robot_entry


@pytest.fixture(scope="session", params=ROBOT_NAMES)
def robot(request) -> RobotEntry:
    """Each registered robot in turn."""
    return robot_entry(request.param)


@pytest.fixture(scope="session")
def robot_mj_model(robot: RobotEntry) -> mujoco.MjModel:
    """``robot``'s generated scene: floor and light including ``<name>.xml``."""
    return mujoco.MjModel.from_xml_path(str(robot.scene_path))


@pytest.fixture(scope="session")
def robot_pin_model(robot: RobotEntry) -> pin.Model:
    """``robot``'s generated URDF, free-flyer."""
    return pin.buildModelFromUrdf(str(robot.urdf_path), pin.JointModelFreeFlyer())


@pytest.fixture(scope="session")
def mj_model() -> mujoco.MjModel:
    """RH-2's generated scene: floor and light including ``rh2.xml``."""
    return mujoco.MjModel.from_xml_path(str(SCENE_PATH))


@pytest.fixture(scope="session")
def pin_model() -> pin.Model:
    """RH-2's generated URDF, free-flyer."""
    return pin.buildModelFromUrdf(str(URDF_PATH), pin.JointModelFreeFlyer())
