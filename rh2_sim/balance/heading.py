"""Heading feedback and landing consistency of a turning walk.

Each foot f carries a sole correction c_f = (Δx, Δy, Δψ) relative to the trunk (trunk axes
[m, m, rad]): the joints of its leg move by δθ = J_leg⁻¹ (Δx, Δy, 0, 0, 0, Δψ) (the sole
translated horizontally and turned about its own vertical, the trunk as the base frame; one
6 × 6 solve per leg and plan sample, :func:`linearise_heading`). What sets it, from the
robot's own sensors only (nothing here reads MuJoCo's state):

1. **Heading feedback (swing).** The trunk IMU's heading ψ_imu (through the bus, T_sc late,
   with its noise) against the plan's trunk heading at the measurement's plan sample:
   e = wrap(ψ_imu − ψ_plan), low-pass filtered (first order, ``heading_cutoff_hz``) into ê.
   During a swing of f (lift-off t₀ to touchdown t₁, plan time) c_f moves by minimum jerk
   from what it held at lift-off to (0, 0, −k ê) (k: ``heading_gain``): the swing foot
   lands at the planned foothold's world yaw although the trunk (and the stance foot under
   it) has turned more or less than planned, and at its planned place relative to the
   trunk.
2. **Landing consistency (double support).** From the foot's contact — its ankle F/T
   normal force above ``landing_contact_force_n`` in the last fifth of the swing, or its
   planned touchdown — for ``landing_absorb_window_s`` after the planned touchdown, c_f
   integrates the measured mismatch of the two soles' relative pose (from the encoders,
   through each leg's sole Jacobian: measured − commanded, trunk axes) with time constant
   ``landing_absorb_time_s``: the landing foot's reference is moved to where the foot
   actually is, so the two legs no longer squeeze or twist the soles against each other through the
   floor (the stiff position loops would otherwise turn millimetres and tenths of a degree
   of landing error into 100 N and 30 N·m of internal load, enough to slide a lightly
   loaded sole).
3. On the ground otherwise c_f is held (changing it there would push the foot against the
   floor and the other foot).

The gains are ``[stabilizer]``'s (:class:`~rh2_sim.params.StabilizerParams`). So a
landing's error does not carry into the following footholds (1), and does not load the
double support (2). Used by :class:`~rh2_sim.balance.stabilizer.Stabilizer` when the
plan turns (:func:`plan_turns`; ``[stabilizer] heading_feedback = "always"`` or ``"off"``
overrides, :func:`heading_feedback_runs`); by default a plan whose footholds all keep one
yaw gets none of it, so its walk is unchanged bit for bit, unless the step adjustment
(:mod:`rh2_sim.balance.step_adjustment`, which runs with it) is on.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

import numpy as np
import pinocchio as pin

from rh2_sim.balance.linearisation import pinocchio_joints
from rh2_sim.params.stabilizer import StabilizerParams
from rh2_sim.planning.gait import FEET, Gait
from rh2_sim.planning.gait_plan import GaitPlan

__all__ = ["EARLY_CONTACT_FRACTION", "HeadingFeedback", "HeadingLinearisation",
           "heading_feedback_runs", "heading_of_wxyz_rad", "linearise_heading", "plan_turns"]

_AXES = (0, 1, 5)  # of a 6-D sole motion (linear x, y, z, angular x, y, z): x, y, yaw


EARLY_CONTACT_FRACTION = 0.8
"""A measured contact ends a swing early only after this fraction of it [-]."""


def plan_turns(gait: Gait) -> bool:
    """True if some foothold of ``gait`` has a yaw other than the initial soles' [rad]."""
    yaws = {gait.initial_foothold(f).yaw_rad for f in FEET}
    yaws |= {step.yaw_rad for step in gait.footsteps}
    return len(yaws) > 1


def heading_feedback_runs(params: StabilizerParams, gait: Gait) -> bool:
    """Whether a walk of ``gait`` with the stabilizer ``params`` gets the heading feedback
    and landing consistency (``[stabilizer] heading_feedback``: ``"turning"`` when
    :func:`plan_turns` or the step adjustment is on (``step_adjustment_gain`` > 0,
    :mod:`rh2_sim.balance.step_adjustment`), ``"always"``, ``"off"``)."""
    mode = params.heading_feedback
    return mode == "always" or (mode == "turning" and (plan_turns(gait)
                                                       or params.step_adjustment_gain > 0))


def heading_of_wxyz_rad(quat_wxyz: np.ndarray) -> float:
    """Heading about the world vertical [rad] of one orientation (w, x, y, z), shape (4,)
    or (1, 4): the angle of the frame's x axis projected on the floor, in (−π, π]."""
    w, x, y, z = np.asarray(quat_wxyz, dtype=float).reshape(4)
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def _wrap(angle_rad: float) -> float:
    return (angle_rad + math.pi) % (2.0 * math.pi) - math.pi


@dataclass(frozen=True)
class HeadingLinearisation:
    """Per plan sample (first axis, n_s samples); joints in ``joint_names`` order; sole
    motions (x, y, yaw) relative to the trunk, trunk axes."""

    joint_names: tuple[str, ...]
    trunk_yaw_rad: np.ndarray
    """The plan's trunk heading [rad], (n_s,)."""
    sole_correction: np.ndarray
    """Joint correction per unit sole motion, the leg's six joints [rad/m, rad/m, rad/rad],
    (n_s, 2 feet, 3, n_joint)."""
    sole_jacobian: np.ndarray
    """∂(sole x, y, yaw)/∂θ [m/rad, m/rad, rad/rad], (n_s, 2 feet, 3, n_joint)."""
    swings_s: tuple[tuple[int, float, float], ...]
    """Per footstep: (foot index 0 left / 1 right, lift-off, touchdown) [s] in plan time."""

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            if isinstance(value, np.ndarray):
                value.setflags(write=False)


def linearise_heading(plan: GaitPlan, robot: str, sole_frames: tuple[str, str],
                      joint_names: tuple[str, ...]) -> HeadingLinearisation:
    """The sole corrections and Jacobians of ``plan`` (robot ``robot``, soles
    ``sole_frames`` = (left, right)) at every plan sample, joints in ``joint_names``
    order."""
    model, data, _, vj, fid = pinocchio_joints(robot, sole_frames, joint_names)
    legs = [np.array([j for j, n in enumerate(joint_names) if n.startswith(side + "_")])
            for side in FEET]
    n_s, n_j = plan.n_samples, len(joint_names)
    correction, jacobian = np.zeros((n_s, 2, 3, n_j)), np.zeros((n_s, 2, 3, n_j))
    unit = np.eye(6)[:, _AXES]
    for s in range(n_s):
        q = np.array(plan.configuration[s], dtype=float)
        q[:3], q[3:7] = 0.0, (0.0, 0.0, 0.0, 1.0)  # the trunk frame as the world
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        for f in range(2):
            jf = pin.getFrameJacobian(model, data, fid[f], pin.LOCAL_WORLD_ALIGNED)[:, vj]
            leg = jf[:, legs[f]]
            correction[s, f][:, legs[f]] = np.linalg.solve(leg, unit).T
            jacobian[s, f][:, legs[f]] = leg[_AXES, :]
    x, y, z, w = np.asarray(plan.configuration)[:, 3:7].T
    trunk_yaw = np.arctan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
    swings = tuple((FEET.index(st.foot), float(st.lift_off_s), float(st.touchdown_s))
                   for st in plan.gait.footsteps)
    return HeadingLinearisation(tuple(joint_names), trunk_yaw, correction, jacobian, swings)


class HeadingFeedback:
    """The corrections' state over one walk (module docstring). :meth:`step` once per
    control tick of ``dt_s`` [s]."""

    def __init__(self, lin: HeadingLinearisation, dt_s: float,
                 params: StabilizerParams | None = None):
        if not dt_s > 0:
            raise ValueError("dt_s must be > 0")
        self.lin, self.dt_s = lin, dt_s
        self.params = params or StabilizerParams()
        self.alpha = 1.0 - math.exp(-2.0 * math.pi * self.params.heading_cutoff_hz * dt_s)
        self._swings_of = tuple(tuple((k, t0, t1) for k, (f, t0, t1) in enumerate(lin.swings_s)
                                      if f == foot) for foot in range(2))  # per foot
        self.reset()

    def reset(self) -> None:
        self.error_rad = 0.0
        """ê: the filtered trunk heading error [rad]."""
        self.correction = np.zeros((2, 3))
        """c_f: per foot (left, right) the sole's (Δx [m], Δy [m], Δψ [rad])."""
        self.correction_rate = np.zeros((2, 3))
        self._held = np.zeros((2, 3))  # c_f at the foot's last lift-off
        self._swing = [-1, -1]  # per foot: the footstep it swings (or last swung), -1: none
        self._landed = [True, True]  # per foot: on the ground since its swing's contact

    def _current_swing(self, foot: int, t_plan_s: float) -> int:
        """The footstep foot ``foot`` swings at ``t_plan_s`` (planned), or -1."""
        for k, t0, t1 in self._swings_of[foot]:
            if t0 <= t_plan_s < t1:
                return k
        return -1

    def step(self, measured_sample: int, imu_yaw_rad: float, t_plan_s: float,
             joint_error_rad: np.ndarray, foot_force_n: np.ndarray,
             correct: bool = True) -> None:
        """One tick: filter the heading error of ``imu_yaw_rad`` [rad] against the plan at
        sample ``measured_sample`` (the measurement instant's); then, at plan time
        ``t_plan_s`` [s], move each foot's correction: ``joint_error_rad`` (n_joint,) the
        encoders minus the reference the joints got (corrections included) [rad],
        ``foot_force_n`` (2,) the ankle F/T normal forces [N]. ``correct`` False: filter
        only (the settle before the plan)."""
        p = self.params
        e = _wrap(imu_yaw_rad - float(self.lin.trunk_yaw_rad[measured_sample]))
        self.error_rad += self.alpha * (e - self.error_rad)
        self.correction_rate[:] = 0.0
        if not correct:
            return
        mismatch = None  # the soles' measured relative pose error, once a foot absorbs
        for foot in range(2):
            k = self._current_swing(foot, t_plan_s)
            if k >= 0 and self._swing[foot] != k:  # lift-off
                self._swing[foot], self._landed[foot] = k, False
                self._held[foot] = self.correction[foot]
            if not self._landed[foot] and k >= 0:
                _, t0, t1 = self.lin.swings_s[k]
                tau = (t_plan_s - t0) / (t1 - t0)
                if (tau >= EARLY_CONTACT_FRACTION
                        and foot_force_n[foot] > p.landing_contact_force_n):
                    self._landed[foot] = True  # an early touchdown
                else:
                    s = tau**3 * (10.0 - 15.0 * tau + 6.0 * tau**2)
                    ds = 30.0 * tau**2 * (1.0 - tau) ** 2 / (t1 - t0)
                    target = np.array([0.0, 0.0, -p.heading_gain * self.error_rad])
                    delta = target - self._held[foot]
                    self.correction[foot] = self._held[foot] + s * delta
                    self.correction_rate[foot] = ds * delta
                    continue
            self._landed[foot] = True
            last = self._swing[foot]
            if last < 0 or t_plan_s > self.lin.swings_s[last][2] + p.landing_absorb_window_s:
                continue  # on the ground: held
            # absorbing: this foot's reference follows the two soles' measured relative pose
            if mismatch is None:
                jac = self.lin.sole_jacobian[measured_sample]
                mismatch = jac[0] @ joint_error_rad - jac[1] @ joint_error_rad  # left − right
            rate = (mismatch if foot == 0 else -mismatch) / p.landing_absorb_time_s
            self.correction[foot] += rate * self.dt_s
            self.correction_rate[foot] = rate

    def joint_offset_rad(self, sample: int) -> np.ndarray:
        """The joint offset [rad] of the corrections at plan sample ``sample``, (n_joint,)."""
        return np.einsum("fa,faj->j", self.correction, self.lin.sole_correction[sample])

    def joint_offsets(self, sample: int) -> tuple[np.ndarray, np.ndarray]:
        """The joint offset [rad] (:meth:`joint_offset_rad`) and its rate [rad/s] of the
        corrections at plan sample ``sample``, each (n_joint,)."""
        return (self.joint_offset_rad(sample),
                np.einsum("fa,faj->j", self.correction_rate, self.lin.sole_correction[sample]))
