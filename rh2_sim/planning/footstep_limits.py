"""Which footsteps a robot's legs can take: reach, no crossing, hip-yaw range.

Each footstep is checked in the frame of the stance foot it steps from (the other foot's
foothold when it lifts off; x along that sole, y to its left):

* **no crossing**: a left foot lands at least ``robot.sole_width_m`` to the left of the
  right (y ≥ sole width), a right foot as far to the right (the soles cannot overlap);
* **reach**: |x| ≤ :data:`STEP_LENGTH_FRACTION` · ℓ and |y| ≤ the initial stance width
  + :data:`STEP_WIDTH_FRACTION` · ℓ, with ℓ the leg length: the straight-leg height of
  the hip-pitch axis above the sole (Pinocchio, the URDF at its neutral configuration;
  RH-2 0.75 m, Talos 0.81 m);
* **turn**: the yaw between the two footholds within the smallest magnitude of the
  hip-yaw joints' URDF limits (both hips, either sign: the trunk, midway in heading, asks
  each hip for half of it, the margin covers the swing).

:func:`check_footsteps` raises a :class:`~rh2_sim.errors.ParameterError` naming the
footstep, the value and the limit, before any planning.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from rh2_sim.errors import ConfigError, ParameterError
from rh2_sim.planning.gait import FEET, Gait, other_foot
from rh2_sim.planning.robot import HumanoidModel
from rh2_sim.planning.scenario import Scenario

__all__ = ["StepLimits", "step_limits", "check_gait_reach", "check_footsteps",
           "STEP_LENGTH_FRACTION", "STEP_WIDTH_FRACTION"]

STEP_LENGTH_FRACTION = 0.4
"""Largest forward/backward foothold separation as a fraction of the leg length [-]
(RH-2: 0.30 m; the paper's step puts the feet 0.20 m apart)."""
STEP_WIDTH_FRACTION = 0.25
"""Largest lateral separation beyond the initial stance width, fraction of the leg [-]."""


@dataclass(frozen=True)
class StepLimits:
    """A robot's footstep limits: lengths [m], yaw [rad]."""

    leg_length_m: float
    max_length_m: float
    min_width_m: float
    max_width_m: float
    max_yaw_rad: float


def _joint(model: pin.Model, name: str) -> int:
    if not model.existJointName(name):
        raise ConfigError(f"footstep checks need the joint {name!r} in the URDF (legs named "
                          "<side>_hip_yaw, <side>_hip_pitch, ...)")
    return model.getJointId(name)


def step_limits(scenario: Scenario, robot: HumanoidModel) -> StepLimits:
    """The :class:`StepLimits` of ``robot`` with ``scenario``'s soles."""
    m, d = robot.model, robot.data
    q = pin.neutral(m)
    pin.framesForwardKinematics(m, d, q)
    legs, yaw = [], []
    for foot in FEET:
        sole = d.oMf[robot.frame_id[robot.spec.sole_frame(foot)]].translation
        legs.append(float(d.oMi[_joint(m, f"{foot}_hip_pitch")].translation[2] - sole[2]))
        j = m.joints[_joint(m, f"{foot}_hip_yaw")].idx_q
        yaw.append(min(abs(m.lowerPositionLimit[j]), abs(m.upperPositionLimit[j])))
    soles = robot.neutral_soles_m()
    width = float(soles["left"][1] - soles["right"][1])
    leg = min(legs)
    return StepLimits(leg, STEP_LENGTH_FRACTION * leg, scenario.robot.sole_width_m,
                      width + STEP_WIDTH_FRACTION * leg, float(min(yaw)))


def _wrap(a: float) -> float:
    return (a + math.pi) % (2.0 * math.pi) - math.pi


def check_gait_reach(gait: Gait, limits: StepLimits) -> None:
    """Refuse the first footstep of ``gait`` outside ``limits`` (module doc), naming it."""
    for k, step in enumerate(gait.footsteps):
        stance = gait.foothold(other_foot(step.foot), step.lift_off_s)
        c, s = math.cos(stance.yaw_rad), math.sin(stance.yaw_rad)
        d = np.asarray(step.position_m[:2]) - np.asarray(stance.position_m[:2])
        dx, dy = float(c * d[0] + s * d[1]), float(-s * d[0] + c * d[1])
        side = dy if step.foot == "left" else -dy
        where = f"footsteps[{k}] ({step.foot}, from the {stance.foot} foot's frame)"
        if side < limits.min_width_m - 1e-9:
            raise ParameterError(
                f"{where} lateral distance", round(side, 4),
                f">= {limits.min_width_m:g} m (robot.sole_width_m) to the "
                f"{step.foot} of the stance foot: the feet would cross")
        if side > limits.max_width_m + 1e-9:
            raise ParameterError(
                f"{where} lateral distance", round(side, 4),
                f"<= {limits.max_width_m:.4g} m (stance width + {STEP_WIDTH_FRACTION:g} x leg "
                f"length {limits.leg_length_m:.3g} m): beyond the legs' reach")
        if abs(dx) > limits.max_length_m + 1e-9:
            raise ParameterError(
                f"{where} step length", round(dx, 4),
                f"|x| <= {limits.max_length_m:.3g} m ({STEP_LENGTH_FRACTION:g} x leg length "
                f"{limits.leg_length_m:.3g} m, hip-pitch axis to sole, straight legs): "
                "beyond the legs' reach")
        turn = _wrap(step.yaw_rad - stance.yaw_rad)
        if abs(turn) > limits.max_yaw_rad + 1e-9:
            raise ParameterError(
                f"{where} turn", f"{math.degrees(turn):.4g} deg",
                f"|turn| <= {math.degrees(limits.max_yaw_rad):.4g} deg (the hip-yaw joints' "
                "URDF range)")


def check_footsteps(scenario: Scenario, robot: HumanoidModel | None = None) -> None:
    """Refuse a ``[walk]`` or ``[[footsteps]]`` scenario whose footsteps ``robot`` (default:
    the scenario's URDF) cannot take (module doc)."""
    from rh2_sim.planning.walk_gait import scenario_gait

    robot = robot or HumanoidModel(scenario.robot)
    check_gait_reach(scenario_gait(scenario, robot.neutral_soles_m()),
                     step_limits(scenario, robot))
