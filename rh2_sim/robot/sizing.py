"""Actuator sizing: the joint torques of the walk against continuous and peak ratings.

Two loads per joint:

- **stance**: the static torque holding the walk's own initial stance (both feet, the
  crouch the walk settles and pre-rolls in; what the joint spring carries at rest). It is
  held as long as the robot stands, so it is compared with the *continuous* rating.
- **per gait**: RMS and peak |τ| over each planned gait, by inverse dynamics of the plan
  (:func:`gait_torques`). RMS is compared with the continuous rating, the peak with the
  peak rating.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from rh2_sim.robot.actuators import JointActuator
from rh2_sim.robot.stance import Pose
from rh2_sim.robot.statics import inverse_dynamics_torques, static_torques

__all__ = ["GaitTorques", "JointSizing", "gait_torques", "size_actuators", "BOTH_SOLES"]

BOTH_SOLES = ("left_sole", "right_sole")

_NEGLIGIBLE_NM = 1e-6


def _margin(rating_nm: float, load_nm: float) -> float:
    """rating / load − 1; ``inf`` for a joint the load does not load."""
    return float("inf") if load_nm < _NEGLIGIBLE_NM else rating_nm / load_nm - 1.0


@dataclass(frozen=True)
class GaitTorques:
    """Joint torques of one planned gait (inverse dynamics), per joint in ``joint_names``."""

    gait: str
    joint_names: tuple[str, ...]
    duration_s: float
    """Length of the plan the RMS is taken over [s]."""
    rms_nm: tuple[float, ...]
    """RMS of τ over the whole plan [N·m]."""
    peak_nm: tuple[float, ...]
    """max |τ| over the plan [N·m]."""
    peak_time_s: tuple[float, ...]
    """Plan time of that peak [s]."""

    def __post_init__(self) -> None:
        n = len(self.joint_names)
        for field in ("rms_nm", "peak_nm", "peak_time_s"):
            if len(getattr(self, field)) != n:
                raise ValueError(f"GaitTorques.{field} needs {n} values, one per joint")

    def of(self, joint: str) -> tuple[float, float]:
        """(RMS, peak) of ``joint`` [N·m]."""
        k = self.joint_names.index(joint)
        return self.rms_nm[k], self.peak_nm[k]


def gait_torques(name: str, plan, model: pin.Model,
                 soles: Sequence[str] = BOTH_SOLES) -> GaitTorques:
    """Inverse dynamics (Pinocchio) of ``plan`` (a :class:`~rh2_sim.planning.GaitPlan` on
    the free-flyer ``model`` of its URDF): at each control sample, rigid flat contacts on
    the soles its gait has on the ground (``soles``: the left and the right sole frame;
    least-norm wrench split in double support, the stance sole alone in single support).
    RMS and peak |τ| per planned joint."""
    frame = dict(zip(("left", "right"), soles, strict=True))
    supports = [tuple(frame[f] for f in p.feet_on_ground) for p in plan.gait.phases]
    v_index = np.array([model.joints[model.getJointId(n)].idx_v - 6 for n in plan.joint_names])
    tau = np.empty((plan.time_s.size, len(plan.joint_names)))
    for k in range(plan.time_s.size):
        tau[k] = inverse_dynamics_torques(model, plan.configuration[k],
                                          plan.generalized_velocity[k],
                                          plan.generalized_acceleration[k],
                                          supports[plan.phase[k]])[v_index]
    peak_k = np.argmax(np.abs(tau), axis=0)
    dt = float(plan.time_s[1] - plan.time_s[0]) if plan.time_s.size > 1 else 0.0
    return GaitTorques(
        gait=name, joint_names=tuple(plan.joint_names),
        duration_s=float(plan.time_s[-1] - plan.time_s[0]) + dt,
        rms_nm=tuple(float(x) for x in np.sqrt(np.mean(tau ** 2, axis=0))),
        peak_nm=tuple(float(x) for x in np.abs(tau).max(axis=0)),
        peak_time_s=tuple(float(plan.time_s[k]) for k in peak_k))


@dataclass(frozen=True)
class JointSizing:
    """One joint's loads and ratings [N·m]."""

    joint: str
    stance_nm: float
    """|τ| holding the walk's initial stance at rest (both feet)."""
    continuous_nm: float
    peak_nm: float
    gait_rms_nm: tuple[float, ...] = ()
    """RMS |τ| of each sized gait, in the order of ``size_actuators``' ``gaits``."""
    gait_peak_nm: tuple[float, ...] = ()
    """Peak |τ| of each sized gait."""

    @property
    def worst_nm(self) -> float:
        """Largest |τ| the joint must produce: the stance or any gait's peak."""
        return max(self.stance_nm, *self.gait_peak_nm, 0.0)

    @property
    def continuous_margin(self) -> float:
        """continuous / stance − 1 [-] (> 0: the joint holds the stance indefinitely)."""
        return _margin(self.continuous_nm, self.stance_nm)

    @property
    def peak_margin(self) -> float:
        """peak rating / :attr:`worst_nm` − 1 [-] (< 0: a torque the drive cannot give)."""
        return _margin(self.peak_nm, self.worst_nm)

    def rms_margin(self, gait: int) -> float:
        """continuous / RMS of gait number ``gait`` − 1 [-]."""
        return _margin(self.continuous_nm, self.gait_rms_nm[gait])


def size_actuators(actuators: Mapping[str, JointActuator], stance: Pose,
                   model: pin.Model | None = None,
                   gaits: Sequence[GaitTorques] = ()) -> tuple[JointSizing, ...]:
    """Static torques (Pinocchio) of ``stance`` on both soles and the ``gaits``' RMS and
    peak torques against ``actuators``' ratings, in ``stance.joint_names`` order.

    ``model``: the robot's free-flyer Pinocchio model (default: RH-2); ``stance``: the walk's
    initial stance (:func:`rh2_sim.planning.robot_gaits.walk_stance`)."""
    stance_nm = np.abs(static_torques(stance, BOTH_SOLES, model=model))
    return tuple(
        JointSizing(name, float(stance_nm[k]), actuators[name].continuous_torque_nm,
                    actuators[name].peak_torque_nm,
                    tuple(g.of(name)[0] for g in gaits), tuple(g.of(name)[1] for g in gaits))
        for k, name in enumerate(stance.joint_names))
