"""Joint torques of a pose or a motion, the contact wrenches of the soles balancing the base.

For a free-floating robot, ``M(q) a + h(q, v) = S ᵀτ + J_cᵀ λ``: the six base rows fix the
contact wrenches λ (least-norm split between several feet), the joint rows then give the
joint torques ``τ = [M a + h]_j − J_c,jᵀ λ``. At rest (``v = a = 0``) ``M a + h`` is the
gravity vector ``g(q)``.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pinocchio as pin

from rh2_sim.robot.rh2 import Rh2Geometry
from rh2_sim.robot.stance import Pose
from rh2_sim.robot.stances import pinocchio_model

__all__ = ["static_torques", "inverse_dynamics_torques"]


def _balanced_by_contacts(model: pin.Model, data: pin.Data, q: np.ndarray,
                          generalized_nm: np.ndarray, supports: Sequence[str]) -> np.ndarray:
    """Joint rows of ``generalized_nm`` (nv,) once the ``supports`` sole frames' wrenches
    (least-norm, world-aligned at each sole) take the six base rows [N·m], shape (nv − 6,)."""
    pin.computeJointJacobians(model, data, q)
    pin.framesForwardKinematics(model, data, q)
    jac = np.vstack([
        pin.getFrameJacobian(model, data, model.getFrameId(name), pin.LOCAL_WORLD_ALIGNED)
        for name in supports])
    wrench = np.linalg.lstsq(jac[:, :6].T, generalized_nm[:6], rcond=None)[0]
    return generalized_nm[6:] - jac[:, 6:].T @ wrench


def static_torques(pose: Pose, supports: Sequence[str],
                   geometry: Rh2Geometry | None = None,
                   model: pin.Model | None = None) -> np.ndarray:
    """Joint torques [N·m] holding ``pose`` at rest on the ``supports`` sole frames
    (e.g. ``("left_sole", "right_sole")``), in ``JOINT_NAMES`` order. Shape (12,).

    ``model``: the free-flyer Pinocchio model of another robot with the same joint names
    and order (default: RH-2 built from ``geometry``)."""
    model = model or pinocchio_model(geometry or Rh2Geometry())
    data = model.createData()
    q = pose.pinocchio_q()
    g = pin.computeGeneralizedGravity(model, data, q)
    return _balanced_by_contacts(model, data, q, g, supports)


def inverse_dynamics_torques(model: pin.Model, q: np.ndarray, v: np.ndarray, a: np.ndarray,
                             supports: Sequence[str]) -> np.ndarray:
    """Joint torques [N·m] of the motion (``q``, ``v``, ``a``: Pinocchio free-flyer
    configuration, velocity, acceleration) with the ``supports`` sole frames carrying the
    base (rigid, flat contacts), in the model's joint order. Shape (nv − 6,)."""
    data = model.createData()
    return _balanced_by_contacts(model, data, q, pin.rnea(model, data, q, v, a), supports)
