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

from rh2_sim.robot.stance import Pose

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
                   model: pin.Model | None = None) -> np.ndarray:
    """Joint torques [N·m] holding ``pose`` at rest on the ``supports`` sole frames
    (e.g. ``("left_sole", "right_sole")``), in ``pose.joint_names`` order. Shape (n,).

    ``model``: the free-flyer Pinocchio model of the pose's robot, its joints in the pose's
    order (:meth:`~rh2_sim.robot.registry.RobotEntry.pinocchio_model`; default: RH-2's)."""
    if model is None:
        from rh2_sim.robot.registry import DEFAULT_ROBOT, robot_entry

        model = robot_entry(DEFAULT_ROBOT).pinocchio_model()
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
