"""The robots the pipeline knows by name: one :class:`RobotEntry` each, in :data:`ROBOTS`.

A robot is a folder, ``models/<name>/`` (shipped as ``rh2_sim/resources/models/<name>/``):
hand-written ``actuators.toml`` and ``gains.toml``, and the files generated from its
description by ``python scripts/generate_models.py`` (``<name>.urdf``, ``<name>.xml``,
``scene.xml``, ``README.md``). Every path derives from the entry's name; the joint names,
leg dimensions, stances and generated files derive from its description through the one
leg pipeline (:mod:`rh2_sim.robot.leg_geometry`, :mod:`rh2_sim.robot.stances`,
:mod:`rh2_sim.robot.generate`). A scenario names its robot (``[robot] name = "rh2"``).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from functools import cache
from pathlib import Path
from types import MappingProxyType

import pinocchio as pin

from rh2_sim.errors import ConfigError, did_you_mean
from rh2_sim.resources import robot_models_dir
from rh2_sim.robot import stances
from rh2_sim.robot.description import RobotDescription
from rh2_sim.robot.leg_geometry import LegGeometry, leg_geometry
from rh2_sim.robot.rh2 import rh2_description
from rh2_sim.robot.stance import Pose
from rh2_sim.robot.talos import talos_crouch_m, talos_description, talos_velocity_limits_rad_s

__all__ = ["RobotEntry", "ROBOTS", "ROBOT_NAMES", "robot_entry", "DEFAULT_ROBOT", "SCENE_FILE"]

SCENE_FILE = "scene.xml"
"""The MJCF scene of every robot folder (floor, light, including ``<name>.xml``)."""


@dataclass(frozen=True)
class RobotEntry:
    """One robot: its name (= its folder ``models/<name>``), its description and what the
    leg pipeline cannot read from the description."""

    name: str
    label: str
    """Human-readable name (``"RH-2"``, ``"Talos"``)."""
    description: Callable[[], RobotDescription]
    """The robot's links, joints, frames and soles (the source of the generated files)."""
    crouch_m: Callable[[], float]
    """How far the standing trunk is below its straight-leg height [m]."""
    walk_gait: str
    """The shipped gait (``gaits/<walk_gait>.toml``) the robot's walk runs by default: its
    initial stance is the one the sizing and the ``stand`` keyframe use."""
    velocity_limits_rad_s: Callable[[], Mapping[str, float]] | None = None
    """The robot's own joint speed limits [rad/s]; the URDF's ``<limit velocity>`` is the
    lower of it and the actuator's no-load speed (``None``: the actuator's)."""

    @property
    def folder(self) -> Path:
        """Shipped ``models/<name>`` (:mod:`rh2_sim.resources`)."""
        return robot_models_dir(self.name)

    @property
    def urdf_path(self) -> Path:
        """Generated URDF (Pinocchio, placo)."""
        return self.folder / f"{self.name}.urdf"

    @property
    def mjcf_path(self) -> Path:
        """Generated MJCF: the robot alone with its joint drives, sensors and keyframe."""
        return self.folder / f"{self.name}.xml"

    @property
    def scene_path(self) -> Path:
        """Generated MJCF scene: floor and light, including the robot's MJCF (load this)."""
        return self.folder / SCENE_FILE

    @property
    def actuators_path(self) -> Path:
        """Per-joint actuator data (hand-written, the source for the drives)."""
        return self.folder / "actuators.toml"

    @property
    def gains_path(self) -> Path:
        """Per-joint controller gains of the walk (hand-written or ``rh2-sim tune``)."""
        return self.folder / "gains.toml"

    @property
    def joint_names(self) -> tuple[str, ...]:
        """The robot's joints, in its description's (and URDF's, MJCF's) order."""
        return self.description().joint_names

    def leg_geometry(self) -> LegGeometry:
        """The leg dimensions the closed-form leg pipeline uses [m]."""
        return _leg_geometry(self)

    def root_height_m(self) -> float:
        """Trunk origin above the soles with straight legs (MJCF qpos0) [m]."""
        return self.leg_geometry().hip_height_straight_m

    def pinocchio_model(self) -> pin.Model:
        """Free-flyer Pinocchio model of the URDF generated from the description."""
        return stances.pinocchio_model(self)

    def standing_pose(self, crouch_m: float | None = None) -> Pose:
        """:func:`rh2_sim.robot.stances.standing_pose` of this robot."""
        return stances.standing_pose(self, crouch_m)

    def single_support_pose(self, stance: str = "right", **kwargs: float) -> Pose:
        """:func:`rh2_sim.robot.stances.single_support_pose` of this robot."""
        return stances.single_support_pose(self, stance, **kwargs)

    def owns_urdf(self, urdf_path: str | Path) -> bool:
        """Whether ``urdf_path`` is this robot's generated URDF: the shipped file or a
        byte-identical copy (such as the repository's ``models/<name>/<name>.urdf``)."""
        path = Path(urdf_path).resolve()
        if path == self.urdf_path.resolve():
            return True
        return (path.is_file() and self.urdf_path.is_file()
                and path.read_bytes() == self.urdf_path.read_bytes())


@cache
def _leg_geometry(robot: RobotEntry) -> LegGeometry:
    return leg_geometry(robot.description())


ROBOTS: Mapping[str, RobotEntry] = MappingProxyType({
    entry.name: entry for entry in (
        RobotEntry("rh2", "RH-2", rh2_description, lambda: stances.STANDING_CROUCH_M,
                   "acyclic_step"),
        RobotEntry("talos", "Talos", talos_description, talos_crouch_m, "talos_step",
                   talos_velocity_limits_rad_s),
    )})
"""Every robot by name: the one place a robot is registered."""
ROBOT_NAMES: tuple[str, ...] = tuple(ROBOTS)
DEFAULT_ROBOT = "rh2"
"""The robot of a scenario that names none."""


def robot_entry(name: str) -> RobotEntry:
    """The robot called ``name`` (one of :data:`ROBOT_NAMES`); raises
    :class:`~rh2_sim.errors.ConfigError` naming the choices otherwise."""
    if name not in ROBOTS:
        raise ConfigError(f"unknown robot {name!r}{did_you_mean(str(name), ROBOT_NAMES)}; "
                          f"choose one of: {', '.join(ROBOT_NAMES)}")
    return ROBOTS[name]
