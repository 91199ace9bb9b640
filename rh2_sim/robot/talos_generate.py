"""Talos's generated model files (``models/talos``): URDF and MJCF with the joint drives.

As for RH-2 (:mod:`rh2_sim.robot.generate`): the MJCF carries every leg joint's drive from
``models/talos/actuators.toml`` with the default bus; qpos0 is the zero configuration
(straight legs) with the soles on the floor. The URDF's joint ``<limit>`` carries each
actuator's peak torque (= Talos's URDF effort) and the lower of the actuator's no-load
speed and Talos's own URDF velocity limit, so the planner keeps to Talos's rated speeds.
"""

from __future__ import annotations

from pathlib import Path

from rh2_sim.resources import robot_models_dir
from rh2_sim.robot.actuators import load_actuators
from rh2_sim.robot.mjcf import DriveBuilder, build_spec, to_mjcf
from rh2_sim.robot.talos import talos_description, talos_leg_geometry, talos_velocity_limits_rad_s
from rh2_sim.robot.urdf import to_urdf

__all__ = ["TALOS_MODELS_DIR", "TALOS_URDF_PATH", "TALOS_MJCF_PATH", "TALOS_ACTUATORS_PATH",
           "TALOS_GAINS_PATH", "talos_generated_files"]

TALOS_MODELS_DIR = robot_models_dir("talos")
"""Shipped ``models/talos`` (:mod:`rh2_sim.resources`)."""
TALOS_URDF_PATH = TALOS_MODELS_DIR / "talos.urdf"
"""Generated URDF (Pinocchio, placo)."""
TALOS_MJCF_PATH = TALOS_MODELS_DIR / "talos.xml"
"""Generated MJCF with the joint drives (MuJoCo)."""
TALOS_ACTUATORS_PATH = TALOS_MODELS_DIR / "actuators.toml"
"""Per-joint actuator data (hand-written, the source for the drives)."""
TALOS_GAINS_PATH = TALOS_MODELS_DIR / "gains.toml"
"""Per-joint controller gains of the walk."""


def talos_generated_files(add_drive: DriveBuilder) -> dict[Path, str]:
    """Path → text of Talos's generated model files (``add_drive``: the plant's
    :func:`~rh2_sim.plant.add_joint_drive`, passed in as for RH-2)."""
    description = talos_description()
    actuators = load_actuators(TALOS_ACTUATORS_PATH)
    velocity = talos_velocity_limits_rad_s()
    drives = {name: a.params for name, a in actuators.items()}
    limits = {name: (a.peak_torque_nm, min(a.no_load_speed_rad_s, velocity[name]))
              for name, a in actuators.items()}
    spec = build_spec(description, drives=drives, add_drive=add_drive,
                      root_height_m=talos_leg_geometry().hip_height_straight_m)
    return {TALOS_URDF_PATH: to_urdf(description, limits), TALOS_MJCF_PATH: to_mjcf(spec)}
