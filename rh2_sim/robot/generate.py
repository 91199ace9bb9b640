"""The generated model files (URDF and MJCF), as text, from the one robot description."""

from __future__ import annotations

from pathlib import Path

from rh2_sim.params.validation import check_choice
from rh2_sim.robot.actuators import load_actuators
from rh2_sim.robot.mjcf import DriveBuilder
from rh2_sim.robot.model_files import mujoco_files
from rh2_sim.robot.paths import MJCF_PATH, URDF_PATH
from rh2_sim.robot.rh2 import Rh2Geometry, rh2_description
from rh2_sim.robot.talos_generate import talos_generated_files
from rh2_sim.robot.urdf import to_urdf

__all__ = ["generated_files", "stale_files", "ROBOTS"]

ROBOTS = ("rh2", "talos")
"""Robots with generated model files (``models/<robot>``)."""


def generated_files(add_drive: DriveBuilder, robot: str = "rh2") -> dict[Path, str]:
    """Path → text of every generated model file of ``robot`` (Talos:
    :func:`~rh2_sim.robot.talos_generate.talos_generated_files`).

    ``add_drive`` is :func:`rh2_sim.plant.add_joint_drive` (passed in: the robot layer does
    not import the plant). The MJCF files (:func:`~rh2_sim.robot.model_files.mujoco_files`:
    ``scene.xml``, ``rh2.xml``, ``README.md``) carry the joint drives built from
    ``models/rh2/actuators.toml`` with the default bus; the URDF's joint limits carry each
    actuator's peak torque and no-load speed. qpos0 is the zero configuration (straight
    legs) with the soles on the floor; keyframe ``stand`` is the walk's initial stance.
    """
    check_choice("robot", robot, ROBOTS)
    if robot == "talos":
        return talos_generated_files(add_drive)
    description = rh2_description()
    actuators = load_actuators()
    limits = {name: (a.peak_torque_nm, a.no_load_speed_rad_s) for name, a in actuators.items()}
    urdf = to_urdf(description, limits)
    return {URDF_PATH: urdf, **mujoco_files("rh2", description, actuators, add_drive,
                                            Rh2Geometry().hip_height_straight_m, MJCF_PATH,
                                            urdf)}


def stale_files(add_drive: DriveBuilder, robot: str = "rh2") -> list[Path]:
    """Committed model files of ``robot`` that differ from what :func:`generated_files`
    writes."""
    return [path for path, text in generated_files(add_drive, robot).items()
            if not path.is_file() or path.read_text() != text]
