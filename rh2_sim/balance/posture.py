"""Sole tilt compensation: in single support the stance ankle turns the leg back towards
upright when the loaded sole tilts on the compliant contact (``[stabilizer]
sole_roll_gain``, ``sole_pitch_gain``), and in advance by the tilt the plan's own wrench
gives it there (``sole_roll_feedforward_gain``, ``sole_pitch_feedforward_gain``); off by
default; ``gaits/walk_forward.toml`` turns on the roll feedforward (0.8).

The plan assumes a rigid floor. On the soft contact a loaded sole rolls and pitches under
its CoP's moment, and the position-controlled robot above it turns with it as one rigid
body: the CoM moves by about the tilt times its height (docs/walking.md, "Stabilizer", the
DCM error under the model errors). Each sole's tilt is measured, never read from the
simulation: its orientation is the IMU's trunk orientation composed with the leg's
kinematics at the encoders,

    R_sole = R_IMU R_ts(θ_plan) (I + [J_f (θ_enc − θ_plan)]×),

R_ts the plan's sole orientation relative to the trunk and J_f its angular Jacobian in the
sole's own frame (one Pinocchio pass over the plan, :func:`linearise_sole_tilt`). The world
vertical seen in the sole frame, u = R_soleᵀ e_z, against the plan's gives the sole's roll
u_y − u_y,plan and pitch −(u_x − u_x,plan) [rad] about its own axes (φ_f). The ankle
correction δφ_f (the sole's roll and pitch relative to the shank, the same joint mapping
H_f as the ankle CoP admittance) follows, through a first-order lag of time constant τ,

    δφ̇_f = (g_ff φ_plan,f + g φ_f − δφ_f)/τ   for the plan's single-support stance sole
                                             (its g φ_f part while it carries
                                             ≥ SOLE_TILT_MIN_FORCE_N),
    δφ̇_f = −δφ_f/τ                          otherwise (swing, landing, double support),

φ_plan,f the plan's stance sole tilt on the nominal contact (:func:`planned_sole_tilt_rad`:
the plan's vertical force at its ZMP over the sole's four corner springs,
:func:`sole_tilt_stiffness_n_m_per_rad`), which needs no measurement;

|δφ_f| ≤ max_sole_tilt_offset_rad: the shank turns back towards its planned orientation in
the world while the sole lies tilted on the floor (the measured tilt does not depend on
the correction itself: the IMU and the encoders both see the ankle move); g = (g_roll,
g_pitch) per axis. A unit g makes the rocking worse: turning the body back over the ankle
takes an ankle torque that tilts the sole further, and the rocking on the contact spring
loses its damping. g_roll = 0.5 alone kept the straight walks' targets on seed 0 (not
turn_left's on seeds 1–3); any pitch gain tried (0.3, 0.5) makes a landing of turn_left
slide. walk_forward.toml sets g_ff,roll = 0.8 alone (τ 0.05 s, a slower CoM–ZMP law and a
longer landing consistency): its DCM error under the model errors falls to 0.45 of the
replay's, and it falls no more often under actuator spread than without; with the
landing consistency's default window the compensated walk fell more often
(docs/walking.md).

After the foot-orientation part of the ground reaction force control of Honda's
stabilizer (Hirai et al. 1998: the ankles adjust the feet's orientation from the measured
body inclination), on the measured state; per tick a few 3 × 3 and 3 × 12 products.

In a fixed order, so the compiled stabilizer update (:mod:`rh2_sim.balance.native_update`)
computes the same numbers bit for bit: J_f (θ_enc − θ_plan) and the ankle mapping's product
are ``numpy.einsum`` contractions of the estimator's and the law's shapes (``fij,j->fi``,
``fjc,nfc->nj``, whose summation order the kernel reproduces and checks); the rest is
Python floats, sums left to right.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

import numpy as np
import pinocchio as pin

from rh2_sim.balance.estimator import rotation_wxyz
from rh2_sim.balance.linearisation import pinocchio_joints
from rh2_sim.planning.gait_plan import GaitPlan
from rh2_sim.robot.contact import STANDARD_GRAVITY_M_S2, ContactParams

__all__ = ["SOLE_TILT_MIN_FORCE_N", "SoleTiltCompensation", "SoleTiltLinearisation",
           "linearise_sole_tilt", "measured_sole_tilt_rad", "sole_tilt_stiffness_n_m_per_rad"]

SOLE_TILT_MIN_FORCE_N = 50.0
"""A sole carrying at least this measured normal force [N] is compensated; below it its
correction returns to the plan."""

_FEET = ("left", "right")


@dataclass(frozen=True)
class SoleTiltLinearisation:
    """Per plan sample (first axis, n_s samples); joints in ``joint_names`` order."""

    joint_names: tuple[str, ...]
    q_rad: np.ndarray
    """Planned joint angles [rad], (n_s, n_joint)."""
    sole_in_trunk: np.ndarray
    """R_ts: the planned sole orientation in the trunk frame [-], (n_s, 2 feet, 3, 3)."""
    sole_angular_jacobian: np.ndarray
    """J_f: the sole's angular velocity relative to the trunk, in the sole's own frame,
    per joint velocity [rad/rad], (n_s, 2 feet, 3, n_joint)."""
    planned_up: np.ndarray
    """The world vertical in the planned sole frame, R_sole,planᵀ e_z [-], (n_s, 2, 3)."""
    on_ground: np.ndarray
    """Whether the plan keeps each sole on the ground [bool], (n_s, 2 feet)."""
    planned_tilt_rad: np.ndarray
    """The plan's single-support stance sole's roll and pitch on the nominal compliant
    contact under the plan's own ZMP and vertical force, (roll, pitch) about the sole's
    axes [rad], (n_s, 2 feet, 2); zero for a swing foot and in double support
    (:func:`planned_sole_tilt_rad`)."""

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            if isinstance(value, np.ndarray):
                value.setflags(write=False)

    @property
    def n_samples(self) -> int:
        return int(self.q_rad.shape[0])


def sole_tilt_stiffness_n_m_per_rad(mass_kg: float, sole_length_m: float,
                                    sole_width_m: float,
                                    contact: ContactParams | None = None) -> tuple[float, float]:
    """(roll, pitch) rotational stiffness of one flat sole on the floor [N·m/rad]: its four
    corner springs K = m g / (8 · sink) (:class:`~rh2_sim.robot.contact.ContactParams`,
    two soles standing) at ±length/2, ±width/2 give K w² about the sole's x axis and K l²
    about its y axis (small tilts, all four corners in contact)."""
    k = (contact or ContactParams()).corner_stiffness_n_per_m(mass_kg, 8)
    return k * sole_width_m ** 2, k * sole_length_m ** 2


def _on_ground(plan: GaitPlan) -> np.ndarray:
    """Whether the plan keeps each sole on the ground, (n_s, 2 feet) [bool]."""
    phase = np.asarray(plan.phase)
    return np.stack([plan.gait.on_ground(f)[phase] for f in _FEET], axis=1)


def planned_sole_tilt_rad(plan: GaitPlan, sole_yaw_rad: np.ndarray, mass_kg: float,
                          stiffness_n_m_per_rad: tuple[float, float],
                          zmp_m: np.ndarray) -> np.ndarray:
    """Per plan sample and foot, the (roll, pitch) [rad] of the plan's single-support
    stance sole on a compliant contact of (roll, pitch) stiffness ``stiffness_n_m_per_rad``
    under the plan's wrench: the vertical force F = m (g + c̈_z) at the ZMP ``zmp_m``
    (n_s, 2) [m] (:func:`linearise_sole_tilt` gives the plan's whole-body one,
    ``plan.whole_body_zmp_m``), d its offset from the sole's centre in the sole frame (yaw
    ``sole_yaw_rad`` (n_s, 2)): roll
    −F d_y / k_roll (the sole's side under the ZMP sinks), pitch +F d_x / k_pitch; zero for
    the swing foot and in double support (n_s, 2, 2)."""
    ground = _on_ground(plan)
    single = ground.sum(axis=1) == 1
    force = mass_kg * (STANDARD_GRAVITY_M_S2 + np.asarray(plan.com_acceleration_m_per_s2)[:, 2])
    out = np.zeros((plan.n_samples, 2, 2))
    k_roll, k_pitch = stiffness_n_m_per_rad
    for f, sole in enumerate((plan.left_sole_m, plan.right_sole_m)):
        d = np.asarray(zmp_m) - np.asarray(sole)[:, :2]
        c, s = np.cos(sole_yaw_rad[:, f]), np.sin(sole_yaw_rad[:, f])
        dx, dy = c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1]
        stance = single & ground[:, f]
        out[:, f, 0] = np.where(stance, -force * dy / k_roll, 0.0)
        out[:, f, 1] = np.where(stance, force * dx / k_pitch, 0.0)
    return out


def linearise_sole_tilt(plan: GaitPlan, robot: str, sole_frames: tuple[str, str],
                        joint_names: tuple[str, ...], sole_size_m: tuple[float, float]
                        ) -> SoleTiltLinearisation:
    """R_ts, J_f, the planned up vectors and the planned contact tilts of ``plan`` (robot
    ``robot``, soles ``sole_frames`` = (left, right), of (length, width) ``sole_size_m``)
    at every plan sample, joints in ``joint_names`` order."""
    model, data, qj, vj, fid = pinocchio_joints(robot, sole_frames, joint_names)
    n_s, n_j = plan.n_samples, len(joint_names)
    rot, jac, up = np.zeros((n_s, 2, 3, 3)), np.zeros((n_s, 2, 3, n_j)), np.zeros((n_s, 2, 3))
    yaw = np.zeros((n_s, 2))
    for s in range(n_s):
        q_world = np.array(plan.configuration[s], dtype=float)
        q = q_world.copy()
        q[:3], q[3:7] = 0.0, (0.0, 0.0, 0.0, 1.0)  # the trunk frame as the world
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        base = pin.XYZQUATToSE3(q_world[:7]).rotation
        for f in range(2):
            r = data.oMf[fid[f]].rotation
            rot[s, f] = r
            jac[s, f] = pin.getFrameJacobian(model, data, fid[f], pin.LOCAL)[3:, vj]
            world = base @ r
            up[s, f] = world.T[:, 2]
            yaw[s, f] = math.atan2(world[1, 0], world[0, 0])
    ground = _on_ground(plan)
    mass = float(pin.computeTotalMass(model))
    # the CoP the plan's whole motion asks of the floor (its swing leg and trunk included),
    # not the cart-table ZMP, which the planner shifts to make it so
    tilt = planned_sole_tilt_rad(plan, yaw, mass, sole_tilt_stiffness_n_m_per_rad(
        mass, float(sole_size_m[0]), float(sole_size_m[1])), plan.whole_body_zmp_m)
    return SoleTiltLinearisation(tuple(joint_names),
                                 np.asarray(plan.configuration)[:, qj].copy(), rot, jac, up,
                                 ground, tilt)


def measured_sole_tilt_rad(lin: SoleTiltLinearisation, sample: int, encoder_rad: np.ndarray,
                           orientation_wxyz) -> np.ndarray:
    """Each sole's measured roll and pitch about its own x and y axes relative to the plan
    [rad], (2 feet, 2), at plan sample ``sample`` from the encoders (n_joint,) and the IMU
    orientation (4,) (module docstring).

    In a fixed order (the compiled update's, :mod:`rh2_sim.balance.native_update`): J_f Δθ
    as the estimator's contraction (``numpy.einsum`` ``fij,j->fi``), the rest on Python
    floats, sums left to right."""
    s = sample
    w = np.einsum("fij,j->fi", lin.sole_angular_jacobian[s],
                  np.asarray(encoder_rad, dtype=float) - lin.q_rad[s]).tolist()
    r0, r1, r2 = rotation_wxyz(orientation_wxyz)[2].tolist()  # R_IMUᵀ e_z
    out = np.empty((2, 2))
    for f in range(2):
        wx, wy, wz = w[f]
        # u = (I + [w]×)ᵀ R_tsᵀ R_IMUᵀ e_z = (I − [w]×) v
        (a00, a01, a02), (a10, a11, a12), (a20, a21, a22) = lin.sole_in_trunk[s, f].tolist()
        vx = a00 * r0 + a10 * r1 + a20 * r2
        vy = a01 * r0 + a11 * r1 + a21 * r2
        vz = a02 * r0 + a12 * r1 + a22 * r2
        ux, uy = vx - (wy * vz - wz * vy), vy - (wz * vx - wx * vz)
        px, py, _ = lin.planned_up[s, f].tolist()
        out[f] = (uy - py, -(ux - px))
    return out


class SoleTiltCompensation:
    """State and tick of the compensation of one walk (module docstring): the soles' roll
    and pitch corrections relative to their shanks ``offset_rad`` (2 feet, 2) [rad] and
    their rates ``rate_rad_s``; ``tilt_rad`` the last measured tilt (2, 2) [rad]."""

    def __init__(self, lin: SoleTiltLinearisation, gain: tuple[float, float], time_s: float,
                 max_offset_rad: float, dt_s: float,
                 feedforward_gain: tuple[float, float] = (0.0, 0.0)):
        """``gain``: (roll, pitch) [-] of the measured tilt; ``feedforward_gain`` (roll,
        pitch) [-] of the plan's contact tilt; ``time_s`` τ [s]; ``dt_s`` the control cycle
        [s]."""
        self.gain = np.array(gain, dtype=float).reshape(2)
        self.feedforward_gain = np.array(feedforward_gain, dtype=float).reshape(2)
        if not (time_s > 0 and dt_s > 0 and max_offset_rad >= 0
                and np.isfinite(self.gain).all() and np.isfinite(self.feedforward_gain).all()):
            raise ValueError("time_s and dt_s must be > 0, max_offset_rad >= 0, gains finite")
        self.lin, self.max_offset_rad = lin, float(max_offset_rad)
        self.dt, self.alpha = float(dt_s), 1.0 - math.exp(-dt_s / time_s)
        self.reset()

    def reset(self) -> None:
        self.offset_rad = np.zeros((2, 2))
        self.rate_rad_s = np.zeros((2, 2))
        self.tilt_rad = np.zeros((2, 2))

    def step(self, sample: int, encoder_rad: np.ndarray, orientation_wxyz,
             normal_force_n, correct: bool = True) -> None:
        """One tick at plan sample ``sample`` (the readings' instant) from the encoders,
        the IMU orientation and the feet's measured normal forces (2,) [N]; ``correct``
        False: measure only (the corrections stay zero)."""
        lin = self.lin
        self.tilt_rad = measured_sole_tilt_rad(lin, sample, encoder_rad, orientation_wxyz)
        if not correct:
            return
        # per sole and axis on Python floats (the compiled update's order)
        fz = np.nan_to_num(np.asarray(normal_force_n, dtype=float).reshape(2)).tolist()
        # the plan's single support only, its stance sole loaded: a landing or lifting
        # foot, and both feet in double support, return to the plan
        ground = [bool(v) for v in lin.on_ground[sample].tolist()]
        single = ground[0] + ground[1] == 1
        gain, feedforward = self.gain.tolist(), self.feedforward_gain.tolist()
        planned, tilt = lin.planned_tilt_rad[sample].tolist(), self.tilt_rad.tolist()
        old = self.offset_rad.tolist()
        lim, alpha, dt = self.max_offset_rad, self.alpha, self.dt
        new, rate = np.empty((2, 2)), np.empty((2, 2))
        for f in range(2):
            active = fz[f] >= SOLE_TILT_MIN_FORCE_N and ground[f] and single
            for c in range(2):
                target = (feedforward[c] * planned[f][c]
                          + (gain[c] * tilt[f][c] if active else 0.0))
                o = old[f][c]
                n = o + alpha * (target - o)
                n = -lim if n < -lim else (lim if n > lim else n)
                new[f, c], rate[f, c] = n, (n - o) / dt
        self.rate_rad_s, self.offset_rad = rate, new

    def joint_offsets(self, ankle_correction: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(offset, rate) of the joints [rad, rad/s], (n_joint,) each, through the ankle
        mapping ``ankle_correction`` (2 feet, n_joint, 2) of the current plan sample: one
        contraction of the two rows, as the law's ankle offsets (``numpy.einsum``
        ``fjc,nfc->nj``, each row's sums as alone; the compiled update's order)."""
        both = np.einsum("fjc,nfc->nj", ankle_correction,
                         np.stack((self.offset_rad, self.rate_rad_s)))
        return both[0], both[1]
