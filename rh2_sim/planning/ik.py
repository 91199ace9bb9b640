"""Whole-body inverse kinematics with placo: soles, CoM and trunk orientation.

For a 12-joint biped with a free-flyer base the tasks (two 6-D sole poses, 3-D CoM, 3-D
trunk orientation) make a square system, so a converged solution reaches every target
exactly. The soles are hard tasks, CoM and trunk soft (their weights only shape the path
of the Newton iterations); joint position limits are constraints of placo's QP. Each sample
is iterated until the step is below :data:`STEP_TOL` and every residual, measured with the
independent Pinocchio model, is below :data:`POSITION_TOL_M` / :data:`ANGLE_TOL_RAD`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin
import placo

from rh2_sim.planning.infeasible import InfeasiblePlanError
from rh2_sim.planning.robot import HumanoidModel

__all__ = ["WholeBodyIK", "IKTargets", "yaw_rotation", "POSITION_TOL_M", "ANGLE_TOL_RAD",
           "STEP_TOL"]

POSITION_TOL_M = 1e-9
ANGLE_TOL_RAD = 1e-9
STEP_TOL = 1e-11
MAX_ITERATIONS = 100
COM_WEIGHT = 1.0
TRUNK_WEIGHT = 1.0


@dataclass(frozen=True)
class IKTargets:
    """Targets of one sample: sole positions [m] (3,), CoM [m] (3,), trunk rotation (3, 3),
    sole yaws about the vertical [rad] (soles flat: rotation ``R_z(yaw)``)."""

    left_sole_m: np.ndarray
    right_sole_m: np.ndarray
    com_m: np.ndarray
    trunk_rotation: np.ndarray
    left_yaw_rad: float = 0.0
    right_yaw_rad: float = 0.0


def yaw_rotation(yaw_rad: float) -> np.ndarray:
    """Rotation (3, 3) by ``yaw_rad`` [rad] about the world's z axis (exactly the identity
    at 0)."""
    c, s = np.cos(yaw_rad), np.sin(yaw_rad)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


class WholeBodyIK:
    """Solves :class:`IKTargets` sample after sample, warm-started from the last solution."""

    def __init__(self, robot: HumanoidModel):
        self.robot = robot
        spec = robot.spec
        r = robot.placo_robot
        r.state.q = robot.initial_guess()
        r.update_kinematics()
        solver = placo.KinematicsSolver(r)
        solver.mask_fbase(False)
        solver.enable_joint_limits(True)
        solver.enable_velocity_limits(False)
        self._left = solver.add_frame_task(spec.left_sole_frame, np.eye(4))
        self._left.configure("left_sole", "hard", 1.0, 1.0)
        self._right = solver.add_frame_task(spec.right_sole_frame, np.eye(4))
        self._right.configure("right_sole", "hard", 1.0, 1.0)
        self._com = solver.add_com_task(np.zeros(3))
        self._com.configure("com", "soft", COM_WEIGHT)
        self._trunk = solver.add_orientation_task(spec.trunk_frame, np.eye(3))
        self._trunk.configure("trunk", "soft", TRUNK_WEIGHT)
        self.solver = solver
        self.max_iterations_used = 0
        self.last_residuals = (0.0, 0.0)
        """:meth:`residuals` of the last :meth:`solve`'s configuration and targets."""

    def residuals(self, q: np.ndarray, targets: IKTargets) -> tuple[float, float]:
        """Largest position error [m] and angle error [rad] of ``q`` (Pinocchio FK)."""
        m, d, spec, fid = self.robot.model, self.robot.data, self.robot.spec, self.robot.frame_id
        pin.framesForwardKinematics(m, d, q)
        com = pin.centerOfMass(m, d, q)
        pos = [np.linalg.norm(com - targets.com_m)]
        ang = []
        for frame, p, yaw in (
            (spec.left_sole_frame, targets.left_sole_m, targets.left_yaw_rad),
            (spec.right_sole_frame, targets.right_sole_m, targets.right_yaw_rad),
        ):
            placement = d.oMf[fid[frame]]
            pos.append(np.linalg.norm(placement.translation - p))
            rotation = placement.rotation if yaw == 0.0 else \
                yaw_rotation(yaw).T @ placement.rotation
            ang.append(np.linalg.norm(pin.log3(rotation)))
        trunk = d.oMf[fid[spec.trunk_frame]].rotation
        ang.append(np.linalg.norm(pin.log3(targets.trunk_rotation.T @ trunk)))
        return float(max(pos)), float(max(ang))

    def solve(self, targets: IKTargets, time_s: float,
              initial_q: np.ndarray | None = None) -> np.ndarray:
        """Configuration q (nq,) reaching ``targets``; raises if it cannot. The Newton
        iterations start from ``initial_q`` (nq,) if given, else from the last solution."""
        left, right = np.eye(4), np.eye(4)
        left[:3, 3], right[:3, 3] = targets.left_sole_m, targets.right_sole_m
        if targets.left_yaw_rad != 0.0:
            left[:3, :3] = yaw_rotation(targets.left_yaw_rad)
        if targets.right_yaw_rad != 0.0:
            right[:3, :3] = yaw_rotation(targets.right_yaw_rad)
        self._left.T_world_frame = left
        self._right.T_world_frame = right
        self._com.target_world = np.asarray(targets.com_m, dtype=float)
        self._trunk.R_world_frame = np.asarray(targets.trunk_rotation, dtype=float)
        r = self.robot.placo_robot
        if initial_q is not None:
            r.state.q = np.asarray(initial_q, dtype=float)
            r.update_kinematics()
        iteration = 0
        while iteration < MAX_ITERATIONS:
            iteration += 1
            step = self.solver.solve(True)
            r.update_kinematics()
            if np.linalg.norm(step) < STEP_TOL:
                break
        self.max_iterations_used = max(self.max_iterations_used, iteration)
        q = np.array(r.state.q)
        pos_err, ang_err = self.residuals(q, targets)
        self.last_residuals = (pos_err, ang_err)
        if pos_err > POSITION_TOL_M or ang_err > ANGLE_TOL_RAD:
            joints = q[self.robot.q_index]
            at_limit = [
                n
                for n, x, lo, hi in zip(
                    self.robot.spec.joint_names,
                    joints,
                    self.robot.lower_rad,
                    self.robot.upper_rad,
                    strict=True,
                )
                if x <= lo + 1e-6 or x >= hi - 1e-6
            ]
            raise InfeasiblePlanError(
                f"IK did not reach the targets at t = {time_s:.4f} s: position error "
                f"{pos_err:.2e} m, angle error {ang_err:.2e} rad after {iteration} iterations"
                + (f"; joints at their limits: {', '.join(at_limit)}" if at_limit else "")
                + " (com.height_m may be out of reach)"
            )
        return q
