"""Where RH-2's data and generated model files live: the package's shipped copy of the
repository's ``models/rh2`` (:mod:`rh2_sim.resources`), found in any installation."""

from __future__ import annotations

from rh2_sim.resources import robot_models_dir

__all__ = ["MODELS_DIR", "URDF_PATH", "MJCF_PATH", "SCENE_PATH", "ACTUATORS_PATH"]

MODELS_DIR = robot_models_dir("rh2")
"""Shipped ``models/rh2``."""
URDF_PATH = MODELS_DIR / "rh2.urdf"
"""Generated URDF (Pinocchio, placo)."""
MJCF_PATH = MODELS_DIR / "rh2.xml"
"""Generated MJCF: the robot alone with its joint drives, sensors and keyframe (MuJoCo)."""
SCENE_PATH = MODELS_DIR / "scene.xml"
"""Generated MJCF scene: floor and light, including ``rh2.xml`` (load this one)."""
ACTUATORS_PATH = MODELS_DIR / "actuators.toml"
"""Per-joint actuator data (hand-written, the source for the drives)."""
