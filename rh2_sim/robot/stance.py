"""Closed-form leg inverse kinematics of any robot with the leg layout of
:mod:`rh2_sim.robot.leg_geometry` (RH-2, Talos), and the whole-robot :class:`Pose`.

Spherical hip, hip-yaw at zero, ankle pitch/roll axes meeting: given where a sole centre
should be in the trunk frame (trunk upright, foot flat and parallel to the trunk), the six
joint angles follow from the law of cosines. Tests check the result against Pinocchio's
forward kinematics of each registered robot's generated URDF.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from rh2_sim.errors import ConfigError
from rh2_sim.params.validation import check_range
from rh2_sim.robot.description import RobotDescription
from rh2_sim.robot.leg_geometry import LegGeometry
from rh2_sim.robot.rh2 import LEG_JOINTS, SIDES

__all__ = ["leg_inverse_kinematics", "spherical_hip_leg_ik", "Pose", "pose_from_soles"]


def spherical_hip_leg_ik(hip_m: np.ndarray, thigh_m: float, shank_m: float,
                         ankle_to_sole_m: float, side: str, sole_m: np.ndarray) -> np.ndarray:
    """The same closed form for any leg of this layout: hip centre ``hip_m`` (trunk frame
    [m]), hip–knee ``thigh_m``, knee–ankle ``shank_m`` and ankle–sole ``ankle_to_sole_m``
    straight down [m]. Returns (hip_yaw … ankle_roll) [rad], shape (6,)."""
    p = np.asarray(sole_m, dtype=float) + np.array([0.0, 0.0, ankle_to_sole_m]) - hip_m
    roll = math.atan2(p[1], -p[2])
    px, pz = p[0], -math.hypot(p[1], p[2])
    a, b = thigh_m, shank_m
    d = math.hypot(px, pz)
    cos_knee = (d * d - a * a - b * b) / (2.0 * a * b)
    if not -1.0 <= cos_knee <= 1.0 or pz >= 0.0:
        raise ConfigError(f"{side} sole at {np.round(sole_m, 4).tolist()} m is out of reach "
                          f"(hip–ankle distance {d:.4f} m, leg {a + b:.4f} m)")
    knee = math.acos(cos_knee)
    # a·u(θh) + b·u(θh+θk) = d·u(θh+γ), with u(θ) = (−sin θ, −cos θ) in the x–z plane.
    gamma = math.atan2(b * math.sin(knee), a + b * math.cos(knee))
    hip_pitch = math.atan2(-px, -pz) - gamma
    return np.array([0.0, roll, hip_pitch, knee, -hip_pitch - knee, -roll])


def leg_inverse_kinematics(legs: LegGeometry, side: str, sole_m: np.ndarray) -> np.ndarray:
    """Joint angles [rad] (hip_yaw … ankle_roll) putting the ``side`` sole centre at
    ``sole_m`` (trunk frame [m]) with the foot flat and parallel to the trunk. Shape (6,).

    Raises :class:`~rh2_sim.errors.ConfigError` if the sole is out of reach.
    """
    return spherical_hip_leg_ik(legs.hip_of(side), legs.thigh_m, legs.shank_m,
                                legs.ankle_to_sole_m, side, sole_m)


@dataclass(frozen=True)
class Pose:
    """A whole-robot configuration: trunk pose in the world and the joint angles."""

    base_position_m: np.ndarray
    """Trunk origin in the world [m], shape (3,)."""
    base_quaternion_wxyz: np.ndarray
    """Trunk orientation (w, x, y, z), shape (4,)."""
    joint_positions_rad: np.ndarray
    """In ``joint_names`` order [rad], shape (n,)."""
    joint_names: tuple[str, ...]
    """The robot's joints (its description's order, the Pinocchio model's)."""

    def pinocchio_q(self) -> np.ndarray:
        """Pinocchio free-flyer configuration (x, y, z, qx, qy, qz, qw, joints), shape (7 + n,)."""
        w, x, y, z = self.base_quaternion_wxyz
        return np.concatenate([self.base_position_m, [x, y, z, w], self.joint_positions_rad])

    def mujoco_qpos(self, model) -> np.ndarray:
        """``qpos`` of a MuJoCo ``model`` of this robot; other joints (rotors) stay at
        ``qpos0``. Shape (model.nq,)."""
        from rh2_sim.robot.mjcf import ROOT_JOINT_NAME

        qpos = model.qpos0.copy()
        adr = model.joint(ROOT_JOINT_NAME).qposadr[0]
        qpos[adr:adr + 3] = self.base_position_m
        qpos[adr + 3:adr + 7] = self.base_quaternion_wxyz
        for name, value in zip(self.joint_names, self.joint_positions_rad, strict=True):
            qpos[model.joint(name).qposadr[0]] = value
        return qpos


def pose_from_soles(description: RobotDescription, legs: LegGeometry, trunk_m: np.ndarray,
                    soles_m: dict[str, np.ndarray]) -> Pose:
    """Upright trunk at ``trunk_m`` (world [m]) and flat feet with sole centres at
    ``soles_m[side]`` (world [m]), for the robot ``description`` with leg dimensions
    ``legs`` (:func:`~rh2_sim.robot.leg_geometry.leg_geometry` of it); raises
    :class:`~rh2_sim.errors.ConfigError` if a joint leaves its range."""
    for side in soles_m:
        if side not in SIDES:
            raise ConfigError(f"unknown side {side!r}; choose one of: {', '.join(SIDES)}")
    by_name = {}
    for side in SIDES:
        q = leg_inverse_kinematics(legs, side, np.asarray(soles_m[side]) - np.asarray(trunk_m))
        for kind, value in zip(LEG_JOINTS, q, strict=True):
            by_name[f"{side}_{kind}"] = value
    q = np.array([by_name[joint.name] for joint in description.joints])
    for joint, value in zip(description.joints, q, strict=True):
        check_range(f"{joint.name} (from inverse kinematics)", value, joint.lower_rad,
                    joint.upper_rad)
    return Pose(np.asarray(trunk_m, dtype=float), np.array([1.0, 0.0, 0.0, 0.0]), q,
                description.joint_names)
