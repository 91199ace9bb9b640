"""The robot descriptions (bottom layer, beside the parameters): RH-2, and Talos.

One Python description (:func:`rh2_description`) generates the URDF (Pinocchio, placo) and
the MJCF (MuJoCo) committed under ``models/rh2``; per-joint actuator data come from
``models/rh2/actuators.toml`` (:func:`load_actuators`). Talos (:func:`talos_description`,
read from the installed ``example-robot-data``) goes the same way into ``models/talos``;
:func:`named_robot` picks either by name. Regenerate the files with
``python scripts/generate_models.py``. The code reads the package's copy of ``models/``
(:mod:`rh2_sim.resources`), so an installed wheel has them.
"""

from rh2_sim.robot.actuators import JointActuator, load_actuators
from rh2_sim.robot.contact import ContactParams
from rh2_sim.robot.description import Frame, Joint, Link, RobotDescription, Sole
from rh2_sim.robot.mjcf import FLOOR_NAME, ROOT_JOINT_NAME, build_spec, to_mjcf
from rh2_sim.robot.paths import ACTUATORS_PATH, MJCF_PATH, MODELS_DIR, SCENE_PATH, URDF_PATH
from rh2_sim.robot.rh2 import JOINT_NAMES, LEG_JOINTS, SIDES, Rh2Geometry, rh2_description
from rh2_sim.robot.robots import ROBOT_NAMES, NamedRobot, named_robot, robot_for_urdf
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
from rh2_sim.robot.talos import talos_description, talos_leg_geometry
from rh2_sim.robot.talos_source import TalosSource, talos_source
from rh2_sim.robot.talos_stances import (
    talos_pinocchio_model,
    talos_single_support_pose,
    talos_standing_pose,
)
from rh2_sim.robot.urdf import to_urdf

__all__ = [
    "ACTUATORS_PATH",
    "ContactParams",
    "FLOOR_NAME",
    "Frame",
    "JOINT_NAMES",
    "Joint",
    "JointActuator",
    "JointSizing",
    "LEG_JOINTS",
    "Link",
    "MJCF_PATH",
    "SCENE_PATH",
    "MODELS_DIR",
    "MassProperties",
    "NamedRobot",
    "Pose",
    "ROBOT_NAMES",
    "ROOT_JOINT_NAME",
    "Rh2Geometry",
    "RobotDescription",
    "SIDES",
    "STANDING_CROUCH_M",
    "Sole",
    "Solid",
    "TalosSource",
    "URDF_PATH",
    "build_spec",
    "leg_inverse_kinematics",
    "load_actuators",
    "mass_properties",
    "named_robot",
    "pinocchio_model",
    "pose_from_soles",
    "rh2_description",
    "robot_for_urdf",
    "single_support_pose",
    "size_actuators",
    "standing_pose",
    "static_torques",
    "talos_description",
    "talos_leg_geometry",
    "talos_pinocchio_model",
    "talos_single_support_pose",
    "talos_source",
    "talos_standing_pose",
    "to_mjcf",
    "to_urdf",
]
