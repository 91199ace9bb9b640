"""Where RH-2's and Talos's data and generated model files live: the package's shipped
copies of the repository's ``models/rh2`` and ``models/talos`` (:mod:`rh2_sim.resources`),
found in any installation."""

from __future__ import annotations

from rh2_sim.resources import robot_models_dir

__all__ = ["MODELS_DIR", "URDF_PATH", "MJCF_PATH", "SCENE_PATH", "ACTUATORS_PATH",
           "TALOS_MODELS_DIR", "TALOS_URDF_PATH", "TALOS_MJCF_PATH", "TALOS_SCENE_PATH",
           "TALOS_ACTUATORS_PATH", "TALOS_GAINS_PATH"]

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

TALOS_MODELS_DIR = robot_models_dir("talos")
"""Shipped ``models/talos``."""
TALOS_URDF_PATH = TALOS_MODELS_DIR / "talos.urdf"
"""Generated URDF (Pinocchio, placo)."""
TALOS_MJCF_PATH = TALOS_MODELS_DIR / "talos.xml"
"""Generated MJCF: the robot alone with its joint drives, sensors and keyframe (MuJoCo)."""
TALOS_SCENE_PATH = TALOS_MODELS_DIR / "scene.xml"
"""Generated MJCF scene: floor and light, including ``talos.xml`` (load this one)."""
TALOS_ACTUATORS_PATH = TALOS_MODELS_DIR / "actuators.toml"
"""Per-joint actuator data (hand-written, the source for the drives)."""
TALOS_GAINS_PATH = TALOS_MODELS_DIR / "gains.toml"
"""Per-joint controller gains of the walk."""
