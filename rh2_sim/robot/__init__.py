"""The robot descriptions (bottom layer, beside the parameters): RH-2, and Talos.

A robot is a folder ``models/<name>/`` and one :class:`RobotEntry` in :data:`ROBOTS`
(:mod:`rh2_sim.robot.registry`), from which every path derives. One leg pipeline serves
every entry: its Python description (:func:`rh2_description`; Talos's
:func:`talos_description`, read from the installed ``example-robot-data``) gives the
joint names, the leg dimensions (:func:`leg_geometry`), the nominal stances
(:mod:`rh2_sim.robot.stances`) and the generated URDF (Pinocchio, placo) and MJCF (MuJoCo)
(:mod:`rh2_sim.robot.generate`); per-joint actuator data come from
``models/<name>/actuators.toml`` (:func:`load_actuators`). Regenerate the files with
``python scripts/generate_models.py``. The code reads the package's copy of ``models/``
(:mod:`rh2_sim.resources`), so an installed wheel has them.
"""

from rh2_sim.robot.actuators import JointActuator, load_actuators
from rh2_sim.robot.contact import ContactParams
from rh2_sim.robot.description import Frame, Joint, Link, RobotDescription, Sole
from rh2_sim.robot.leg_geometry import LegGeometry, leg_geometry
from rh2_sim.robot.mjcf import FLOOR_NAME, ROOT_JOINT_NAME, build_spec, to_mjcf
from rh2_sim.robot.paths import ACTUATORS_PATH, MJCF_PATH, MODELS_DIR, SCENE_PATH, URDF_PATH
from rh2_sim.robot.registry import (
    DEFAULT_ROBOT,
    ROBOT_NAMES,
    ROBOTS,
    RobotEntry,
    robot_entry,
)
from rh2_sim.robot.rh2 import JOINT_NAMES, LEG_JOINTS, SIDES, Rh2Geometry, rh2_description
from rh2_sim.robot.sizing import JointSizing, size_actuators
from rh2_sim.robot.solids import MassProperties, Solid, mass_properties
from rh2_sim.robot.stance import Pose, leg_inverse_kinematics, pose_from_soles
from rh2_sim.robot.stances import (
    STANDING_CROUCH_M,
    pinocchio_model,
    single_support_pose,
    standing_pose,
)
from rh2_sim.robot.statics import static_torques
from rh2_sim.robot.talos import talos_description
from rh2_sim.robot.talos_source import TalosSource, talos_source
from rh2_sim.robot.urdf import to_urdf

__all__ = [
    "ACTUATORS_PATH",
    "ContactParams",
    "DEFAULT_ROBOT",
    "FLOOR_NAME",
    "Frame",
    "JOINT_NAMES",
    "Joint",
    "JointActuator",
    "JointSizing",
    "LEG_JOINTS",
    "LegGeometry",
    "Link",
    "MJCF_PATH",
    "SCENE_PATH",
    "MODELS_DIR",
    "MassProperties",
    "Pose",
    "ROBOTS",
    "ROBOT_NAMES",
    "ROOT_JOINT_NAME",
    "Rh2Geometry",
    "RobotDescription",
    "RobotEntry",
    "SIDES",
    "STANDING_CROUCH_M",
    "Sole",
    "Solid",
    "TalosSource",
    "URDF_PATH",
    "build_spec",
    "leg_geometry",
    "leg_inverse_kinematics",
    "load_actuators",
    "mass_properties",
    "pinocchio_model",
    "pose_from_soles",
    "rh2_description",
    "robot_entry",
    "single_support_pose",
    "size_actuators",
    "standing_pose",
    "static_torques",
    "talos_description",
    "talos_source",
    "to_mjcf",
    "to_urdf",
]
