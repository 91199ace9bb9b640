"""The plan's kinematics linearised at every plan sample, so the stabilizer's per-tick work
is a few small matrix products (Pinocchio runs once, before the walk).

At plan sample s, with the trunk as the base frame (its origin and axes), for each foot f:
the CoM relative to the sole r_f = c − p_f and its Jacobian J_f = ∂r_f/∂θ (3 × n_joint;
it depends on the joint angles only); the joint correction G (n_joint × 2) that moves the
CoM horizontally by Δc relative to both soles while the soles keep their poses relative to
each other (each leg's 6 joints solve J_leg δθ = (−δb, 0), the trunk translating by δb,
then δb = M⁻¹Δc with M = I + ∂c/∂θ · δθ/δb); the joint correction H_f (n_joint × 2) that
rotates sole f about its own x (roll) and y (pitch) axes relative to its shank (the
ankle's two joints); the joint correction V_f (n_joint) that raises sole f by one metre
along the trunk's z relative to the trunk (its leg's 6 joints, J_leg δθ = (0, 0, 1, 0, 0,
0)). Plus whether the plan keeps both feet on the ground, and the plan's world quantities
the estimator compares with: R r_f (R the planned trunk orientation), the soles' positions
and headings, the cart-table ZMP.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Any

import numpy as np
import pinocchio as pin

from rh2_sim.planning.gait_plan import GaitPlan
from rh2_sim.robot.registry import robot_entry

__all__ = ["PlanLinearisation", "linearise_plan", "pinocchio_joints", "FEET"]

FEET = ("left", "right")


@dataclass(frozen=True)
class PlanLinearisation:
    """Per plan sample s (first axis, n_s samples); joints in ``joint_names`` order."""

    joint_names: tuple[str, ...]
    q_rad: np.ndarray
    """Planned joint angles [rad], (n_s, n_joint)."""
    com_from_sole_m: np.ndarray
    """r_f: CoM − sole origin in the trunk frame [m], (n_s, 2, 3)."""
    com_jacobian_m_per_rad: np.ndarray
    """J_f = ∂r_f/∂θ in the trunk frame [m/rad], (n_s, 2, 3, n_joint)."""
    planned_com_from_sole_m: np.ndarray
    """R r_f in world axes (R: planned trunk orientation) [m], (n_s, 2, 3)."""
    com_correction_rad_per_m: np.ndarray
    """G: joint correction per metre of horizontal CoM shift (world x, y) [rad/m],
    (n_s, n_joint, 2)."""
    ankle_correction: np.ndarray
    """H_f: joint correction per radian of sole roll and pitch [rad/rad],
    (n_s, 2, n_joint, 2)."""
    sole_lift_correction_rad_per_m: np.ndarray
    """V_f: joint correction per metre of raising sole f along the trunk's z relative to
    the trunk [rad/m], (n_s, 2, n_joint) (its own leg's joints only)."""
    both_feet_planned: np.ndarray
    """Whether the plan keeps both feet on the ground [bool], (n_s,)."""
    sole_xy_m: np.ndarray
    """Planned sole origins in the world [m], (n_s, 2, 2)."""
    sole_yaw_rad: np.ndarray
    """Planned sole headings in the world [rad], (n_s, 2)."""
    zmp_m: np.ndarray
    """The plan's cart-table ZMP [m], (n_s, 2)."""
    com_height_m: float
    """Mean planned CoM height above the soles [m] (the LIPM's z_c)."""

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            if isinstance(value, np.ndarray):
                value.setflags(write=False)

    @property
    def n_samples(self) -> int:
        return int(self.q_rad.shape[0])


def _yaw(rotation: np.ndarray) -> float:
    return float(np.arctan2(rotation[1, 0], rotation[0, 0]))


def pinocchio_joints(robot: str, sole_frames: tuple[str, str],
                     joint_names: tuple[str, ...]) -> tuple[Any, Any, np.ndarray, np.ndarray,
                                                           list[int]]:
    """Robot ``robot``'s Pinocchio model and data, the configuration and velocity indices
    of ``joint_names`` (in that order) and the frame ids of ``sole_frames``: what every
    plan linearisation of the stabilizer starts from."""
    model = pin.Model(robot_entry(robot).pinocchio_model())
    q_index = np.array([model.joints[model.getJointId(n)].idx_q for n in joint_names])
    v_index = np.array([model.joints[model.getJointId(n)].idx_v for n in joint_names])
    return (model, model.createData(), q_index, v_index,
            [model.getFrameId(f) for f in sole_frames])


def linearise_plan(plan: GaitPlan, robot: str, sole_frames: tuple[str, str],
                   joint_names: tuple[str, ...]) -> PlanLinearisation:
    """Linearise ``plan`` (of robot ``robot``, soles ``sole_frames`` = (left, right)) with
    the joints in ``joint_names`` order (the walk plant's)."""
    model, data, qj, vj, fid = pinocchio_joints(robot, sole_frames, joint_names)
    n_j = len(joint_names)
    legs = [np.array([j for j, n in enumerate(joint_names) if n.startswith(side + "_")])
            for side in FEET]
    ankles = [[joint_names.index(f"{side}_ankle_roll"), joint_names.index(f"{side}_ankle_pitch")]
              for side in FEET]
    n_s = plan.n_samples
    out = {k: np.zeros(s) for k, s in (
        ("r", (n_s, 2, 3)), ("J", (n_s, 2, 3, n_j)), ("Rr", (n_s, 2, 3)), ("G", (n_s, n_j, 2)),
        ("H", (n_s, 2, n_j, 2)), ("V", (n_s, 2, n_j)), ("xy", (n_s, 2, 2)), ("yaw", (n_s, 2)),
        ("z", (n_s,)))}
    for s in range(n_s):
        q_world = np.array(plan.configuration[s], dtype=float)
        q = q_world.copy()
        q[:3], q[3:7] = 0.0, (0.0, 0.0, 0.0, 1.0)  # the trunk frame as the world
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        com = pin.centerOfMass(model, data, q, False)
        jcom = pin.jacobianCenterOfMass(model, data, q, False)[:, vj]
        base = pin.XYZQUATToSE3(q_world[:7])
        q_delta = np.zeros((n_j, 3))  # joint correction per unit trunk translation δb
        for f in range(2):
            frame = data.oMf[fid[f]]
            jf = pin.getFrameJacobian(model, data, fid[f], pin.LOCAL_WORLD_ALIGNED)[:, vj]
            out["r"][s, f] = com - frame.translation
            out["J"][s, f] = jcom - jf[:3]
            out["Rr"][s, f] = base.rotation @ out["r"][s, f]
            world = base * frame
            out["xy"][s, f] = world.translation[:2]
            out["yaw"][s, f] = _yaw(world.rotation)
            out["z"][s] += 0.5 * (base.rotation @ out["r"][s, f])[2]
            leg = legs[f]
            rhs = np.zeros((6, 3))
            rhs[:3] = -np.eye(3)
            q_delta[leg] = np.linalg.solve(jf[:, leg], rhs)
            out["V"][s, f][leg] = -q_delta[leg, 2]  # the trunk down = the sole up
            axes = frame.rotation[:, :2].T  # sole x, y in the trunk frame
            a = axes @ jf[3:, ankles[f]]  # (roll, pitch of the sole) per ankle joint
            out["H"][s, f][ankles[f]] = np.linalg.inv(a)
        # horizontal only: δb in the trunk frame's x, y (the plan's trunk is upright)
        m = np.eye(2) + jcom[:2] @ q_delta[:, :2]
        r_yaw = base.rotation[:2, :2]  # world x, y → trunk x, y: R^T
        out["G"][s] = q_delta[:, :2] @ np.linalg.inv(m) @ r_yaw.T
    return PlanLinearisation(
        joint_names=tuple(joint_names), q_rad=np.asarray(plan.configuration)[:, qj].copy(),
        com_from_sole_m=out["r"], com_jacobian_m_per_rad=out["J"],
        planned_com_from_sole_m=out["Rr"], com_correction_rad_per_m=out["G"],
        ankle_correction=out["H"], sole_lift_correction_rad_per_m=out["V"],
        both_feet_planned=(plan.gait.on_ground("left") & plan.gait.on_ground("right"))[
            np.asarray(plan.phase)].copy(),
        sole_xy_m=out["xy"], sole_yaw_rad=out["yaw"],
        zmp_m=np.asarray(plan.zmp_m, dtype=float).copy(), com_height_m=float(out["z"].mean()))
