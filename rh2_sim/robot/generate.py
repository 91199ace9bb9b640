"""The generated model files of a registered robot (URDF and MJCF), as text, from its one
description (:class:`~rh2_sim.robot.registry.RobotEntry`)."""

from __future__ import annotations

from pathlib import Path

from rh2_sim.robot.actuators import load_actuators
from rh2_sim.robot.mjcf import DriveBuilder
from rh2_sim.robot.model_files import mujoco_files
from rh2_sim.robot.registry import DEFAULT_ROBOT, robot_entry
from rh2_sim.robot.urdf import to_urdf

__all__ = ["generated_files", "stale_files"]


def generated_files(add_drive: DriveBuilder, robot: str = DEFAULT_ROBOT) -> dict[Path, str]:
    """Path → text of every generated model file of ``robot`` (``models/<robot>``).

    ``add_drive`` is :func:`rh2_sim.plant.add_joint_drive` (passed in: the robot layer does
    not import the plant). The MJCF files (:func:`~rh2_sim.robot.model_files.mujoco_files`:
    ``scene.xml``, ``<robot>.xml``, ``README.md``) carry the joint drives built from
    ``models/<robot>/actuators.toml`` with the default bus; the URDF's joint limits carry
    each actuator's peak torque and its no-load speed (or the robot's own speed limit if
    lower, :attr:`~rh2_sim.robot.registry.RobotEntry.velocity_limits_rad_s`). qpos0 is the
    zero configuration (straight legs) with the soles on the floor; keyframe ``stand`` is
    the walk's initial stance.
    """
    entry = robot_entry(robot)
    description = entry.description()
    actuators = load_actuators(entry.actuators_path)
    velocity = entry.velocity_limits_rad_s() if entry.velocity_limits_rad_s else {}
    limits = {name: (a.peak_torque_nm, min(a.no_load_speed_rad_s, velocity[name])
                     if name in velocity else a.no_load_speed_rad_s)
              for name, a in actuators.items()}
    urdf = to_urdf(description, limits)
    return {entry.urdf_path: urdf,
            **mujoco_files(entry, description, actuators, add_drive, urdf)}


def stale_files(add_drive: DriveBuilder, robot: str = DEFAULT_ROBOT) -> list[Path]:
    """Committed model files of ``robot`` that differ from what :func:`generated_files`
    writes."""
    return [path for path, text in generated_files(add_drive, robot).items()
            if not path.is_file() or path.read_text() != text]
