"""RH-2's (the default robot's) shipped files, derived from its registry entry
(:func:`rh2_sim.robot.registry.robot_entry`); another robot's are its entry's properties."""

from __future__ import annotations

from rh2_sim.robot.registry import DEFAULT_ROBOT, robot_entry

__all__ = ["MODELS_DIR", "URDF_PATH", "MJCF_PATH", "SCENE_PATH", "ACTUATORS_PATH"]

_RH2 = robot_entry(DEFAULT_ROBOT)
MODELS_DIR = _RH2.folder
"""Shipped ``models/rh2``."""
URDF_PATH = _RH2.urdf_path
"""Generated URDF (Pinocchio, placo)."""
MJCF_PATH = _RH2.mjcf_path
"""Generated MJCF: the robot alone with its joint drives, sensors and keyframe (MuJoCo)."""
SCENE_PATH = _RH2.scene_path
"""Generated MJCF scene: floor and light, including ``rh2.xml`` (load this one)."""
ACTUATORS_PATH = _RH2.actuators_path
"""Per-joint actuator data (hand-written, the source for the drives)."""

