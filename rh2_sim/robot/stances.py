"""Nominal whole-robot stances of any registered robot: standing, and the single-support
pose in the middle of a 20 cm step.

Both place the trunk upright and the feet flat (the closed-form leg IK,
:func:`~rh2_sim.robot.stance.pose_from_soles`), and move the trunk horizontally until the
centre of mass (Pinocchio, on the URDF generated from the robot's description) is where the
stance needs it. The trunk stands ``crouch_m`` below its straight-leg height (default: the
robot's :attr:`~rh2_sim.robot.registry.RobotEntry.crouch_m`).
"""

from __future__ import annotations

from functools import cache
from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin

from rh2_sim.errors import ConfigError
from rh2_sim.params.validation import check_range
from rh2_sim.robot.stance import Pose, pose_from_soles
from rh2_sim.robot.urdf import to_urdf

if TYPE_CHECKING:
    from rh2_sim.robot.registry import RobotEntry

__all__ = ["STANDING_CROUCH_M", "standing_pose", "single_support_pose", "pinocchio_model"]

STANDING_CROUCH_M = 0.04
"""RH-2's trunk lowered below its straight-leg height when standing [m]: knees ≈ 41° bent,
enough reach left for a 20 cm step (hip–ankle distance ≤ 0.60 m of the 0.63 m leg)."""
_COM_TOL_M = 1e-10


@cache
def _model(robot: RobotEntry) -> pin.Model:
    return pin.buildModelFromXML(to_urdf(robot.description()), pin.JointModelFreeFlyer())


def pinocchio_model(robot: RobotEntry) -> pin.Model:
    """Free-flyer Pinocchio model of the URDF generated from ``robot``'s description."""
    return _model(robot)


def _balance(robot: RobotEntry, height_m: float, soles: dict[str, np.ndarray],
             com_target_xy_m: np.ndarray) -> Pose:
    """Shift the trunk horizontally until the CoM's xy is ``com_target_xy_m``."""
    model = pinocchio_model(robot)
    data = model.createData()
    description, legs = robot.description(), robot.leg_geometry()
    trunk = np.array([com_target_xy_m[0], com_target_xy_m[1], height_m])
    for _ in range(50):
        pose = pose_from_soles(description, legs, trunk, soles)
        err = pin.centerOfMass(model, data, pose.pinocchio_q())[:2] - com_target_xy_m
        if np.max(np.abs(err)) < _COM_TOL_M:
            return pose
        trunk[:2] -= err  # the CoM moves almost one-for-one with the trunk
    raise ConfigError(f"{robot.label}: CoM balancing did not converge")  # pragma: no cover


def _crouch(robot: RobotEntry, crouch_m: float | None) -> float:
    crouch_m = robot.crouch_m() if crouch_m is None else crouch_m
    check_range("crouch_m", crouch_m, 0.0, 0.2)
    return crouch_m


def standing_pose(robot: RobotEntry, crouch_m: float | None = None) -> Pose:
    """Both feet flat under the hips (sole centres at y = ±half the hip spacing, z = 0),
    trunk ``crouch_m`` [m] below its straight-leg height, CoM above the soles' midpoint."""
    legs = robot.leg_geometry()
    height_m = legs.hip_height_straight_m - _crouch(robot, crouch_m)
    half = legs.half_spacing_m
    soles = {"left": np.array([0.0, half, 0.0]), "right": np.array([0.0, -half, 0.0])}
    return _balance(robot, height_m, soles, np.zeros(2))


def single_support_pose(robot: RobotEntry, stance: str = "right", com_ahead_m: float = 0.0,
                        swing_forward_m: float = 0.1, swing_lift_m: float = 0.04,
                        crouch_m: float | None = None) -> Pose:
    """All weight on the ``stance`` foot (sole centre at x = 0, y = ∓half the hip spacing),
    CoM ``com_ahead_m`` ahead of that sole centre, the swing sole ``swing_forward_m`` ahead
    and ``swing_lift_m`` above the floor [m]: the middle of the paper's 20 cm, 4 cm step."""
    legs = robot.leg_geometry()
    height_m = legs.hip_height_straight_m - _crouch(robot, crouch_m)
    check_range("com_ahead_m", com_ahead_m, -0.5 * legs.sole_length_m, 0.5 * legs.sole_length_m)
    half = legs.half_spacing_m
    y = {"left": half, "right": -half}
    swing = "left" if stance == "right" else "right"
    soles = {stance: np.array([0.0, y[stance], 0.0]),
             swing: np.array([swing_forward_m, y[swing], swing_lift_m])}
    return _balance(robot, height_m, soles, np.array([com_ahead_m, y[stance]]))
