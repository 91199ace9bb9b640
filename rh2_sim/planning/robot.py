"""The robot as the planner sees it: a URDF, frame names, joint order and limits.

Robot-agnostic: everything comes from a :class:`~rh2_sim.planning.scenario.RobotSpec`.
Two models are built from the one URDF: placo's ``HumanoidRobot`` (whole-body IK) and an
independent Pinocchio model with a free-flyer base (derivatives, checks). Both use
Pinocchio's URDF parser, so their configuration layouts agree; this is verified.
"""

from __future__ import annotations

import ctypes
import os
import sys
import tempfile
import warnings
from contextlib import contextmanager

import numpy as np
import pinocchio as pin
import placo

from rh2_sim.errors import ConfigError
from rh2_sim.planning.scenario import LEGS, RobotSpec
from rh2_sim.planning.urdf_check import validate_robot_urdf

__all__ = ["HumanoidModel", "initial_guess_margin_rad"]

initial_guess_margin_rad = 0.3
"""Joints whose range starts or ends at 0 start this far inside it [rad] (bends the knees,
so that the IK does not start at the straight-leg singularity)."""


PLACO_HEAD_WARNING = b"WARNING: Can't find head frames in the model, camera_look_at won't work"
"""What placo's ``HumanoidRobot`` prints (C++, on stderr) for a robot without head frames."""


@contextmanager
def _without_placo_head_warning():
    """Capture file descriptors 1 and 2 around the block and write back everything except
    placo's head-frames warning (a C++ print that Python's ``warnings`` cannot filter)."""
    sys.stdout.flush()
    sys.stderr.flush()
    saved = {fd: os.dup(fd) for fd in (1, 2)}
    captured = {fd: tempfile.TemporaryFile() for fd in (1, 2)}
    for fd, f in captured.items():
        os.dup2(f.fileno(), fd)
    try:
        yield
    finally:
        sys.stdout.flush()
        sys.stderr.flush()
        ctypes.CDLL(None).fflush(None)  # C/C++ buffers, before the descriptors come back
        for fd, f in captured.items():
            os.dup2(saved[fd], fd)
            os.close(saved[fd])
            f.seek(0)
            text = f.read().replace(PLACO_HEAD_WARNING, b"")
            f.close()
            if text.strip():
                os.write(fd, text.lstrip(b"\n"))


class HumanoidModel:
    """placo + Pinocchio models of one humanoid, and the names the planner needs."""

    def __init__(self, spec: RobotSpec):
        path = spec.urdf_path
        validate_robot_urdf(spec)  # a URDF with spec's joints and frames, or a ConfigError
        self.spec = spec
        try:
            with _without_placo_head_warning():
                self.placo_robot = placo.HumanoidRobot(str(path))
            self.model = pin.buildModelFromUrdf(str(path), pin.JointModelFreeFlyer())
        except (ValueError, RuntimeError) as exc:  # a URDF the parsers reject all the same
            raise ConfigError(f"robot.urdf_path = {str(path)!r}: placo/Pinocchio cannot load "
                              f"it: {' '.join(str(exc).split())}") from exc
        self.data = self.model.createData()
        if list(self.model.names) != list(self.placo_robot.model.names):
            raise ConfigError(f"placo and Pinocchio disagree on the joints of {str(path)!r}")
        ids = [self.model.getJointId(n) for n in spec.joint_names]
        self.q_index = np.array([self.model.joints[i].idx_q for i in ids])
        """Column of each planned joint in the configuration vector q (nq,)."""
        self.v_index = np.array([self.model.joints[i].idx_v for i in ids])
        """Column of each planned joint in the velocity vector v (nv,)."""
        self.lower_rad = self.model.lowerPositionLimit[self.q_index].copy()
        self.upper_rad = self.model.upperPositionLimit[self.q_index].copy()
        limit = self.model.velocityLimit[self.v_index].copy()
        if np.any(limit <= 0.0):
            # URDF velocity="0" (or missing) means "not given": do not treat it as 0 rad/s
            missing = [n for n, v in zip(spec.joint_names, limit, strict=True) if v <= 0.0]
            warnings.warn(
                f"{str(path)!r} gives no velocity limit for {', '.join(missing)}; "
                "joint velocities of the plan are not limited there",
                stacklevel=2,
            )
        self.velocity_limit_rad_per_s = np.where(limit > 0.0, limit, np.inf)
        """URDF velocity limits [rad/s]; ``inf`` where the URDF gives none."""
        self.frame_id = {
            name: self.model.getFrameId(name)
            for name in (spec.left_sole_frame, spec.right_sole_frame, spec.trunk_frame)
        }

    @property
    def n_joint(self) -> int:
        return len(self.spec.joint_names)

    @property
    def mass_kg(self) -> float:
        return float(sum(inertia.mass for inertia in self.model.inertias))

    def initial_guess(self) -> np.ndarray:
        """A configuration (nq,) with every joint inside its limits, knees bent."""
        q = pin.neutral(self.model)
        lo, hi = self.model.lowerPositionLimit[7:], self.model.upperPositionLimit[7:]
        m = initial_guess_margin_rad
        q[7:] = np.clip(
            0.0, np.minimum(lo + m, 0.5 * (lo + hi)), np.maximum(hi - m, 0.5 * (lo + hi))
        )
        return q

    def neutral_soles_m(self) -> dict:
        """Sole positions at q = neutral, shifted so the soles touch z = 0 at x = 0 [m]."""
        q = pin.neutral(self.model)
        pin.framesForwardKinematics(self.model, self.data, q)
        soles = {
            leg: self.data.oMf[self.frame_id[self.spec.sole_frame(leg)]].translation.copy()
            for leg in LEGS
        }
        offset = np.array(
            [np.mean([p[0] for p in soles.values()]), 0.0, min(p[2] for p in soles.values())]
        )
        return {leg: p - offset for leg, p in soles.items()}
