"""The stabilizer's control law, array-shaped over a batch of walks (leading axis ``n``).

Horizontal quantities are (x, y) in world axes, relative to the plan; ``ω = √(g/z_c)``.
Per control tick of length dt (equations in ``docs/walking.md``, "Stabilizer"):

1. filters (first order, cut-off f_c): ê_c ← ê_c + α(e_c − ê_c), ė ← ė + α((ê_c − ê_c⁻)/dt − ė),
   α = 1 − exp(−2π f_c dt); the DCM error e_ξ = ê_c + ė/ω (Englsberger's capture point);
   the measured ZMP error Δp_meas through the same filter.
2. DCM tracking (Englsberger 2015, Kajita 2010): ξ̇ = ω(ξ − p), so the desired ZMP
   Δp_d = (1 + k_ξ/ω) e_ξ makes ė_ξ = −k_ξ e_ξ (clipped to ±max_zmp_shift); with
   k_i > 0 (Caron's DCM-PI) plus k_i I, I the leaky integral of e_ξ (İ = e_ξ − I/T_leak,
   from the plan's start, held so that |k_i I| ≤ max_zmp_shift): a steady DCM bias moves
   the desired ZMP until it is gone.
3. CoM correction with ZMP feedback (Choi et al. 2007 / Kajita 2010's CoM–ZMP law):
   Δċ = k_p (Δp_meas − Δp_d) − k_c ê_c − Δc/T_leak, Δc clipped to ±max_com_offset.
4. Ankle CoP admittance (damping control, Caron et al. 2019): per loaded foot, the CoP error
   in the sole frame d = R(−ψ)(Δp_d − Δp_meas) times F_z gives the ankle torque error;
   pitch rate = +A F_z d_x (toes down moves the CoP forward), roll rate = −A F_z d_y, minus
   the leak; unloaded feet only leak back.
5. Foot force difference control (Kajita et al. 2010), :meth:`StabilizerLaw.foot_force_step`:
   the desired split of the measured total normal force F = F_L + F_R puts the desired ZMP
   p_d on the segment between the planned soles, α = clip((p_d − p_R)·(p_L − p_R) /
   |p_L − p_R|², 0, 1), ΔF_d = (2α − 1) F; the soles' height difference (relative to the
   trunk, left raised by Δz/2, right lowered by Δz/2) moves at
   Δż = K_f ((F_L − F_R) − ΔF_d) − Δz/T_leak while the plan keeps both feet down and one of
   them carries ≥ :data:`FOOT_FORCE_MIN_N`, or both do (an early landing), else it only
   leaks back; |Δz| ≤ max_foot_height_difference.

Nothing here knows MuJoCo, the robot or where the inputs come from.
"""

from __future__ import annotations

import math

import numpy as np

from rh2_sim.params.stabilizer import StabilizerParams

__all__ = ["FOOT_FORCE_MIN_N", "StabilizerLaw", "desired_zmp_shift_m"]

FOOT_FORCE_MIN_N = 30.0
"""A foot carrying at least this normal force [N] counts as loaded for the foot force
difference control."""


def desired_zmp_shift_m(dcm_error_m: np.ndarray, omega_per_s: float,
                        dcm_gain_per_s: float) -> np.ndarray:
    """Δp_d = (1 + k_ξ/ω) e_ξ [m]: the ZMP shift making the DCM error decay at k_ξ."""
    return (1.0 + dcm_gain_per_s / omega_per_s) * np.asarray(dcm_error_m)


_STATE = (  # attribute, trailing shape, columns of the state buffer (n, 26)
    ("com_error_m", (2,)), ("com_rate_m_s", (2,)), ("dcm_error_m", (2,)),
    ("zmp_shift_m", (2,)), ("dcm_integral_m_s", (2,)), ("com_offset_m", (2,)),
    ("com_offset_rate_m_s", (2,)), ("ankle_offset_rad", (2, 2)), ("ankle_rate_rad_s", (2, 2)),
    ("zmp_error_m", (2,)), ("foot_height_difference_m", ()),
    ("foot_height_difference_rate_m_s", ()))
_BIG = float(np.finfo(float).max)


def _clip(x: float, lo: float, hi: float) -> float:
    """``np.clip`` of one float (NaN stays NaN)."""
    return lo if x < lo else hi if x > hi else x


def _force_n(v: float) -> float:
    """``np.clip(np.nan_to_num(v), 0, None)`` of one float [N]."""
    return 0.0 if v != v or v < 0.0 else v if v <= _BIG else _BIG


def _floats(x: np.ndarray) -> list[float]:
    """The values of one walk's input (any shape) as Python floats."""
    if type(x) is not np.ndarray or x.dtype != np.float64:
        x = np.asarray(x, dtype=float)
    return x.ravel().tolist()


class StabilizerLaw:
    """State and update of the law for ``n`` walks at once (module docstring).

    Attributes after :meth:`step` (shapes for n walks): ``com_error_m`` (n, 2) filtered
    ê_c, ``com_rate_m_s`` (n, 2), ``dcm_error_m`` (n, 2), ``dcm_integral_m_s`` (n, 2) I
    [m·s], ``zmp_shift_m`` (n, 2) Δp_d,
    ``com_offset_m`` (n, 2) Δc and ``com_offset_rate_m_s``, ``ankle_offset_rad`` (n, 2
    feet, 2: roll, pitch) and ``ankle_rate_rad_s``; after :meth:`foot_force_step`
    ``foot_height_difference_m`` (n,) Δz and ``foot_height_difference_rate_m_s``.
    They are views of one state buffer, updated in place.

    One walk (``n = 1``, the closed loop's) runs the same arithmetic on Python floats, in
    the same order (each result bit for bit the array path's: ``tests/balance/test_law.py``
    checks them equal); ``n > 1`` runs it on arrays.
    """

    com_error_m: np.ndarray
    com_rate_m_s: np.ndarray
    dcm_error_m: np.ndarray
    zmp_shift_m: np.ndarray
    dcm_integral_m_s: np.ndarray
    com_offset_m: np.ndarray
    com_offset_rate_m_s: np.ndarray
    ankle_offset_rad: np.ndarray
    ankle_rate_rad_s: np.ndarray
    zmp_error_m: np.ndarray
    foot_height_difference_m: np.ndarray
    foot_height_difference_rate_m_s: np.ndarray

    def __init__(self, params: StabilizerParams, omega_per_s: float, dt_s: float, n: int = 1):
        if not (omega_per_s > 0 and dt_s > 0):
            raise ValueError("omega_per_s and dt_s must be > 0")
        self.params, self.omega, self.dt = params, float(omega_per_s), float(dt_s)
        self.alpha = 1.0 - math.exp(-2.0 * math.pi * params.velocity_cutoff_hz * dt_s)
        self.n = n
        self._trig: tuple[list[float], list[float], list[float]] | None = None
        self.reset()

    def reset(self) -> None:
        n = self.n
        width = sum(math.prod(shape) for _, shape in _STATE)
        self._state = np.zeros((n, width))
        self._flat = self._state.reshape(-1)  # n = 1: the 26 values in _STATE's order
        column = 0
        for name, shape in _STATE:
            size = math.prod(shape)
            view = self._state[:, column:column + size].reshape((n, *shape))
            assert np.shares_memory(view, self._state)
            setattr(self, name, view)
            column += size
        self._started = False

    def step(self, com_error_m: np.ndarray, zmp_error_m: np.ndarray, normal_force_n: np.ndarray,
             foot_yaw_rad: np.ndarray, correct: bool = True) -> None:
        """One tick. ``com_error_m`` (n, 2): estimated CoM − planned CoM (relative to the
        feet); ``zmp_error_m`` (n, 2): measured − planned ZMP (NaN: no contact measured);
        ``normal_force_n`` (n, 2 feet) measured; ``foot_yaw_rad`` (n, 2 feet) the soles'
        planned headings. ``correct=False``: run the filters only (the corrections stay
        zero)."""
        if self.n == 1:
            self._step_one(com_error_m, zmp_error_m, normal_force_n, foot_yaw_rad, correct)
            return
        p, a, dt, w = self.params, self.alpha, self.dt, self.omega
        raw = np.asarray(com_error_m, dtype=float)
        if not self._started:  # start the filters at the first reading, at rest
            self.com_error_m[:] = raw
            self._started = True
        previous = self.com_error_m.copy()
        self.com_error_m += a * (raw - self.com_error_m)
        self.com_rate_m_s += a * ((self.com_error_m - previous) / dt - self.com_rate_m_s)
        self.dcm_error_m[:] = self.com_error_m + self.com_rate_m_s / w
        limit = p.max_zmp_shift_m
        shift = desired_zmp_shift_m(self.dcm_error_m, w, p.dcm_gain_per_s)
        if p.dcm_integral_gain_per_s > 0 and correct:
            # leaky integral of the DCM error; held where k_i·I would exceed the ZMP limit
            ki = p.dcm_integral_gain_per_s
            integral = self.dcm_integral_m_s + dt * (self.dcm_error_m
                                                     - self.dcm_integral_m_s / p.leak_time_s)
            self.dcm_integral_m_s[:] = np.clip(integral, -limit / ki, limit / ki)
            shift = shift + ki * self.dcm_integral_m_s
        self.zmp_shift_m[:] = np.clip(shift, -limit, limit)
        zmp = np.asarray(zmp_error_m, dtype=float)
        measured = np.isfinite(zmp).all(axis=-1, keepdims=True)
        # the measured ZMP error through the same filter (held while unmeasured)
        self.zmp_error_m[:] = np.where(measured, self.zmp_error_m
                                       + a * (np.nan_to_num(zmp) - self.zmp_error_m),
                                       self.zmp_error_m)
        tracking = np.where(measured, self.zmp_error_m - self.zmp_shift_m, 0.0)
        if not correct:
            return
        leak = 1.0 / p.leak_time_s
        rate = (p.zmp_gain_per_s * tracking - p.com_gain_per_s * self.com_error_m
                - leak * self.com_offset_m)
        new = np.clip(self.com_offset_m + rate * dt, -p.max_com_offset_m, p.max_com_offset_m)
        self.com_offset_rate_m_s[:] = (new - self.com_offset_m) / dt
        self.com_offset_m[:] = new
        # ankle CoP admittance: the same ZMP error at each loaded foot, in its sole frame
        fz = np.clip(np.nan_to_num(np.asarray(normal_force_n, dtype=float)), 0.0, None)
        c, s = np.cos(foot_yaw_rad), np.sin(foot_yaw_rad)
        dx, dy = -tracking[:, None, 0], -tracking[:, None, 1]  # desired − measured
        local_x, local_y = c * dx + s * dy, -s * dx + c * dy
        gain = p.ankle_admittance_rad_per_n_m_s * fz
        ankle_rate = np.stack([-gain * local_y, gain * local_x], axis=-1)  # roll, pitch
        ankle_rate -= leak * self.ankle_offset_rad
        limit = p.max_ankle_offset_rad
        new_ankle = np.clip(self.ankle_offset_rad + ankle_rate * dt, -limit, limit)
        self.ankle_rate_rad_s[:] = (new_ankle - self.ankle_offset_rad) / dt
        self.ankle_offset_rad[:] = new_ankle

    def _cos_sin(self, yaw: list[float]) -> tuple[list[float], list[float]]:
        """``np.cos``, ``np.sin`` of the two soles' yaw [rad] (kept while the yaw is)."""
        if self._trig is None or self._trig[0] != yaw:
            angle = np.array(yaw)
            self._trig = (yaw, np.cos(angle).tolist(), np.sin(angle).tolist())
        return self._trig[1], self._trig[2]

    def _step_one(self, com_error_m: np.ndarray, zmp_error_m: np.ndarray,
                  normal_force_n: np.ndarray, foot_yaw_rad: np.ndarray, correct: bool) -> None:
        """:meth:`step` of one walk on Python floats: the array path's operations in its
        order, on the state buffer read and written once."""
        p, a, dt, w = self.params, self.alpha, self.dt, self.omega
        (cx, cy, vx, vy, _, _, sx, sy, ix, iy, ox, oy, orx, ory, a0, a1, a2, a3, r0, r1, r2,
         r3, ex, ey, dz, dz_rate) = self._flat.tolist()
        rx, ry = _floats(com_error_m)
        if not self._started:  # start the filters at the first reading, at rest
            cx, cy = rx, ry
            self._started = True
        px, py = cx, cy
        cx, cy = cx + a * (rx - cx), cy + a * (ry - cy)
        vx, vy = vx + a * ((cx - px) / dt - vx), vy + a * ((cy - py) / dt - vy)
        qx, qy = cx + vx / w, cy + vy / w  # the DCM error
        limit = p.max_zmp_shift_m
        k = 1.0 + p.dcm_gain_per_s / w
        sx, sy = k * qx, k * qy
        ki = p.dcm_integral_gain_per_s
        if ki > 0 and correct:
            held, tl = limit / ki, p.leak_time_s
            ix = _clip(ix + dt * (qx - ix / tl), -held, held)
            iy = _clip(iy + dt * (qy - iy / tl), -held, held)
            sx, sy = sx + ki * ix, sy + ki * iy
        sx, sy = _clip(sx, -limit, limit), _clip(sy, -limit, limit)
        zx, zy = _floats(zmp_error_m)
        if math.isfinite(zx) and math.isfinite(zy):  # measured: filter, else hold
            ex, ey = ex + a * (zx - ex), ey + a * (zy - ey)
            tx, ty = ex - sx, ey - sy
        else:
            tx = ty = 0.0
        if correct:  # else the corrections and their rates stay as they are
            leak, m = 1.0 / p.leak_time_s, p.max_com_offset_m
            kp, kc = p.zmp_gain_per_s, p.com_gain_per_s
            nx = _clip(ox + (kp * tx - kc * cx - leak * ox) * dt, -m, m)
            ny = _clip(oy + (kp * ty - kc * cy - leak * oy) * dt, -m, m)
            orx, ory, ox, oy = (nx - ox) / dt, (ny - oy) / dt, nx, ny
            # ankle CoP admittance: the same ZMP error at each loaded foot, in its sole frame
            f0, f1 = _floats(normal_force_n)
            f0, f1 = _force_n(f0), _force_n(f1)
            (c0, c1), (s0, s1) = self._cos_sin(_floats(foot_yaw_rad))
            dx, dy = -tx, -ty  # desired − measured
            lim, adm = p.max_ankle_offset_rad, p.ankle_admittance_rad_per_n_m_s
            g0, g1 = adm * f0, adm * f1
            n0 = _clip(a0 + (-g0 * (-s0 * dx + c0 * dy) - leak * a0) * dt, -lim, lim)
            n1 = _clip(a1 + (g0 * (c0 * dx + s0 * dy) - leak * a1) * dt, -lim, lim)
            n2 = _clip(a2 + (-g1 * (-s1 * dx + c1 * dy) - leak * a2) * dt, -lim, lim)
            n3 = _clip(a3 + (g1 * (c1 * dx + s1 * dy) - leak * a3) * dt, -lim, lim)
            r0, r1, r2, r3 = (n0 - a0) / dt, (n1 - a1) / dt, (n2 - a2) / dt, (n3 - a3) / dt
            a0, a1, a2, a3 = n0, n1, n2, n3
        self._flat[:] = (cx, cy, vx, vy, qx, qy, sx, sy, ix, iy, ox, oy, orx, ory,
                         a0, a1, a2, a3, r0, r1, r2, r3, ex, ey, dz, dz_rate)

    def foot_force_step(self, normal_force_n: np.ndarray, sole_xy_m: np.ndarray,
                        planned_zmp_m: np.ndarray, both_planned: np.ndarray) -> None:
        """The foot force difference control's tick (module docstring, 5), after
        :meth:`step` (it uses this tick's Δp_d). ``normal_force_n`` (n, 2 feet) measured
        [N]; ``sole_xy_m`` (n, 2 feet, 2) the planned soles, ``planned_zmp_m`` (n, 2) the
        plan's ZMP [m]; ``both_planned`` (n,): the plan keeps both feet on the ground."""
        if self.n == 1:
            self._foot_force_one(normal_force_n, sole_xy_m, planned_zmp_m, both_planned)
            return
        p, dt = self.params, self.dt
        fz = np.clip(np.nan_to_num(np.asarray(normal_force_n, dtype=float)), 0.0, None)
        loaded = fz >= FOOT_FORCE_MIN_N
        active = (np.asarray(both_planned, dtype=bool) & loaded.any(-1)) | loaded.all(-1)
        soles = np.asarray(sole_xy_m, dtype=float)
        left, right = soles[:, 0], soles[:, 1]
        d = left - right
        desired = np.asarray(planned_zmp_m, dtype=float) + self.zmp_shift_m
        alpha = np.clip(np.einsum("ni,ni->n", desired - right, d)
                        / np.maximum(np.einsum("ni,ni->n", d, d), 1e-12), 0.0, 1.0)
        error = (fz[:, 0] - fz[:, 1]) - (2.0 * alpha - 1.0) * fz.sum(-1)
        dz = self.foot_height_difference_m.copy()
        rate = np.where(active, p.foot_force_gain_m_per_n_s * error, 0.0) - dz / p.leak_time_s
        limit = p.max_foot_height_difference_m
        new = np.clip(dz + rate * dt, -limit, limit)
        self.foot_height_difference_rate_m_s[:] = (new - dz) / dt
        self.foot_height_difference_m[:] = new

    def _foot_force_one(self, normal_force_n: np.ndarray, sole_xy_m: np.ndarray,
                        planned_zmp_m: np.ndarray, both_planned: np.ndarray) -> None:
        """:meth:`foot_force_step` of one walk on Python floats, in the array path's order."""
        p, dt = self.params, self.dt
        f0, f1 = _floats(normal_force_n)
        f0, f1 = _force_n(f0), _force_n(f1)
        l0, l1 = f0 >= FOOT_FORCE_MIN_N, f1 >= FOOT_FORCE_MIN_N
        active = (bool(np.asarray(both_planned, dtype=bool).reshape(())) and (l0 or l1)) or (
            l0 and l1)
        xl, yl, xr, yr = _floats(sole_xy_m)
        zx, zy = _floats(planned_zmp_m)
        sx, sy = self._flat.item(6), self._flat.item(7)
        dx, dy = xl - xr, yl - yr
        alpha = _clip((((zx + sx) - xr) * dx + ((zy + sy) - yr) * dy)
                      / max(dx * dx + dy * dy, 1e-12), 0.0, 1.0)
        error = (f0 - f1) - (2.0 * alpha - 1.0) * (f0 + f1)
        dz = self._flat.item(24)
        rate = (p.foot_force_gain_m_per_n_s * error if active else 0.0) - dz / p.leak_time_s
        limit = p.max_foot_height_difference_m
        new = _clip(dz + rate * dt, -limit, limit)
        self._flat[24:26] = (new, (new - dz) / dt)
