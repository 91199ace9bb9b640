"""Talos's generated model files (``models/talos``): URDF, and MJCF with the joint drives
(``scene.xml`` including ``talos.xml``, and ``README.md``).

As for RH-2 (:mod:`rh2_sim.robot.generate`): the MJCF carries every leg joint's drive from
``models/talos/actuators.toml`` with the default bus; qpos0 is the zero configuration
(straight legs) with the soles on the floor. The URDF's joint ``<limit>`` carries each
actuator's peak torque (= Talos's URDF effort) and the lower of the actuator's no-load
speed and Talos's own URDF velocity limit, so the planner keeps to Talos's rated speeds.
"""

from __future__ import annotations

from pathlib import Path

from rh2_sim.robot.actuators import load_actuators
from rh2_sim.robot.mjcf import DriveBuilder
from rh2_sim.robot.model_files import mujoco_files
from rh2_sim.robot.paths import (  # re-exported; defined beside RH-2's paths
    TALOS_ACTUATORS_PATH,
    TALOS_GAINS_PATH,
    TALOS_MJCF_PATH,
    TALOS_MODELS_DIR,
    TALOS_SCENE_PATH,
    TALOS_URDF_PATH,
)
from rh2_sim.robot.talos import talos_description, talos_leg_geometry, talos_velocity_limits_rad_s
from rh2_sim.robot.urdf import to_urdf

__all__ = ["TALOS_MODELS_DIR", "TALOS_URDF_PATH", "TALOS_MJCF_PATH", "TALOS_SCENE_PATH",
           "TALOS_ACTUATORS_PATH",
           "TALOS_GAINS_PATH", "talos_generated_files"]


def talos_generated_files(add_drive: DriveBuilder) -> dict[Path, str]:
    """Path → text of Talos's generated model files (``add_drive``: the plant's
    :func:`~rh2_sim.plant.add_joint_drive`, passed in as for RH-2)."""
    description = talos_description()
    actuators = load_actuators(TALOS_ACTUATORS_PATH)
    velocity = talos_velocity_limits_rad_s()
    limits = {name: (a.peak_torque_nm, min(a.no_load_speed_rad_s, velocity[name]))
              for name, a in actuators.items()}
    urdf = to_urdf(description, limits)
    return {TALOS_URDF_PATH: urdf,
            **mujoco_files("talos", description, actuators, add_drive,
                           talos_leg_geometry().hip_height_straight_m, TALOS_MJCF_PATH, urdf)}
