"""Where the robot's data and generated model files live (repository ``models/rh2``)."""

from __future__ import annotations

from pathlib import Path

__all__ = ["MODELS_DIR", "URDF_PATH", "MJCF_PATH", "SCENE_PATH", "ACTUATORS_PATH"]

MODELS_DIR = Path(__file__).resolve().parents[2] / "models" / "rh2"
URDF_PATH = MODELS_DIR / "rh2.urdf"
"""Generated URDF (Pinocchio, placo)."""
MJCF_PATH = MODELS_DIR / "rh2.xml"
"""Generated MJCF: the robot alone with its joint drives, sensors and keyframe (MuJoCo)."""
SCENE_PATH = MODELS_DIR / "scene.xml"
"""Generated MJCF scene: floor and light, including ``rh2.xml`` (load this one)."""
ACTUATORS_PATH = MODELS_DIR / "actuators.toml"
"""Per-joint actuator data (hand-written, the source for the drives)."""
