"""The robots the pipeline knows by name (``--robot rh2|talos``): their files and stances.

Both have the same 12 leg joints (``JOINT_NAMES``) and frames, so the sizing, the planner,
the plant and the walk take either; this picks which description, generated files,
actuator data, gains and nominal poses to use.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import pinocchio as pin

from rh2_sim.errors import ConfigError, did_you_mean
from rh2_sim.robot.description import RobotDescription
from rh2_sim.robot.paths import ACTUATORS_PATH, MJCF_PATH, MODELS_DIR, URDF_PATH
from rh2_sim.robot.stance import Pose

__all__ = ["NamedRobot", "named_robot", "robot_for_urdf", "ROBOT_NAMES"]

ROBOT_NAMES = ("rh2", "talos")


@dataclass(frozen=True)
class NamedRobot:
    """One robot's description, files and nominal stances."""

    name: str
    label: str
    """Human-readable name (``"RH-2"``, ``"Talos"``)."""
    urdf_path: Path
    mjcf_path: Path
    actuators_path: Path
    gains_path: Path
    description: Callable[[], RobotDescription]
    root_height_m: Callable[[], float]
    """Trunk origin above the soles with straight legs (MJCF qpos0) [m]."""
    pinocchio_model: Callable[[], pin.Model]
    standing_pose: Callable[[], Pose]
    single_support_pose: Callable[..., Pose]
    """Signature of :func:`rh2_sim.robot.stances.single_support_pose`."""
    walk_gait: str
    """The shipped gait (``gaits/<walk_gait>.toml``) the robot's walk runs by default: its
    initial stance is the one the sizing and the ``stand`` keyframe use."""


def _rh2() -> NamedRobot:
    from rh2_sim.robot.rh2 import Rh2Geometry, rh2_description
    from rh2_sim.robot.stances import pinocchio_model, single_support_pose, standing_pose

    return NamedRobot("rh2", "RH-2", URDF_PATH, MJCF_PATH, ACTUATORS_PATH,
                      MODELS_DIR / "gains.toml", rh2_description,
                      lambda: Rh2Geometry().hip_height_straight_m, pinocchio_model,
                      standing_pose, single_support_pose, "acyclic_step")


def _talos() -> NamedRobot:
    from rh2_sim.robot import paths as files
    from rh2_sim.robot.talos import talos_description, talos_leg_geometry
    from rh2_sim.robot.talos_stances import (
        talos_pinocchio_model,
        talos_single_support_pose,
        talos_standing_pose,
    )

    return NamedRobot("talos", "Talos", files.TALOS_URDF_PATH, files.TALOS_MJCF_PATH,
                      files.TALOS_ACTUATORS_PATH, files.TALOS_GAINS_PATH, talos_description,
                      lambda: talos_leg_geometry().hip_height_straight_m,
                      talos_pinocchio_model, talos_standing_pose, talos_single_support_pose,
                      "talos_step")


def named_robot(name: str) -> NamedRobot:
    """The robot called ``name`` (one of :data:`ROBOT_NAMES`)."""
    if name not in ROBOT_NAMES:
        raise ConfigError(f"unknown robot {name!r}{did_you_mean(name, ROBOT_NAMES)}; choose "
                          f"one of: {', '.join(ROBOT_NAMES)}")
    return _rh2() if name == "rh2" else _talos()


def robot_for_urdf(urdf_path: str | Path) -> str | None:
    """The name of the robot whose generated URDF is ``urdf_path`` (the shipped file, or a
    byte-identical copy such as the repository's ``models/<robot>/<robot>.urdf``), or
    ``None`` (another robot's URDF, e.g. a test biped)."""
    path = Path(urdf_path).resolve()
    robots = [named_robot(name) for name in ROBOT_NAMES]
    for robot in robots:
        if robot.urdf_path.resolve() == path:
            return robot.name
    if not path.is_file():
        return None
    data = path.read_bytes()
    for robot in robots:
        if robot.urdf_path.is_file() and robot.urdf_path.read_bytes() == data:
            return robot.name
    return None
