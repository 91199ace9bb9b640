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


class StabilizerLaw:
    """State and update of the law for ``n`` walks at once (module docstring).

    Attributes after :meth:`step` (shapes for n walks): ``com_error_m`` (n, 2) filtered
    ê_c, ``com_rate_m_s`` (n, 2), ``dcm_error_m`` (n, 2), ``dcm_integral_m_s`` (n, 2) I
    [m·s], ``zmp_shift_m`` (n, 2) Δp_d,
    ``com_offset_m`` (n, 2) Δc and ``com_offset_rate_m_s``, ``ankle_offset_rad`` (n, 2
    feet, 2: roll, pitch) and ``ankle_rate_rad_s``; after :meth:`foot_force_step`
    ``foot_height_difference_m`` (n,) Δz and ``foot_height_difference_rate_m_s``.
    """

    def __init__(self, params: StabilizerParams, omega_per_s: float, dt_s: float, n: int = 1):
        if not (omega_per_s > 0 and dt_s > 0):
            raise ValueError("omega_per_s and dt_s must be > 0")
        self.params, self.omega, self.dt = params, float(omega_per_s), float(dt_s)
        self.alpha = 1.0 - math.exp(-2.0 * math.pi * params.velocity_cutoff_hz * dt_s)
        self.n = n
        self.reset()

    def reset(self) -> None:
        n = self.n
        self.com_error_m = np.zeros((n, 2))
        self.com_rate_m_s = np.zeros((n, 2))
        self.dcm_error_m = np.zeros((n, 2))
        self.zmp_shift_m = np.zeros((n, 2))
        self.dcm_integral_m_s = np.zeros((n, 2))
        self.com_offset_m = np.zeros((n, 2))
        self.com_offset_rate_m_s = np.zeros((n, 2))
        self.ankle_offset_rad = np.zeros((n, 2, 2))
        self.ankle_rate_rad_s = np.zeros((n, 2, 2))
        self.zmp_error_m = np.zeros((n, 2))
        self.foot_height_difference_m = np.zeros(n)
        self.foot_height_difference_rate_m_s = np.zeros(n)
        self._started = False

    def step(self, com_error_m: np.ndarray, zmp_error_m: np.ndarray, normal_force_n: np.ndarray,
             foot_yaw_rad: np.ndarray, correct: bool = True) -> None:
        """One tick. ``com_error_m`` (n, 2): estimated CoM − planned CoM (relative to the
        feet); ``zmp_error_m`` (n, 2): measured − planned ZMP (NaN: no contact measured);
        ``normal_force_n`` (n, 2 feet) measured; ``foot_yaw_rad`` (n, 2 feet) the soles'
        planned headings. ``correct=False``: run the filters only (the corrections stay
        zero)."""
        p, a, dt, w = self.params, self.alpha, self.dt, self.omega
        raw = np.asarray(com_error_m, dtype=float)
        if not self._started:  # start the filters at the first reading, at rest
            self.com_error_m[:] = raw
            self._started = True
        previous = self.com_error_m.copy()
        self.com_error_m += a * (raw - self.com_error_m)
        self.com_rate_m_s += a * ((self.com_error_m - previous) / dt - self.com_rate_m_s)
        self.dcm_error_m = self.com_error_m + self.com_rate_m_s / w
        limit = p.max_zmp_shift_m
        shift = desired_zmp_shift_m(self.dcm_error_m, w, p.dcm_gain_per_s)
        if p.dcm_integral_gain_per_s > 0 and correct:
            # leaky integral of the DCM error; held where k_i·I would exceed the ZMP limit
            ki = p.dcm_integral_gain_per_s
            integral = self.dcm_integral_m_s + dt * (self.dcm_error_m
                                                     - self.dcm_integral_m_s / p.leak_time_s)
            self.dcm_integral_m_s = np.clip(integral, -limit / ki, limit / ki)
            shift = shift + ki * self.dcm_integral_m_s
        self.zmp_shift_m = np.clip(shift, -limit, limit)
        zmp = np.asarray(zmp_error_m, dtype=float)
        measured = np.isfinite(zmp).all(axis=-1, keepdims=True)
        # the measured ZMP error through the same filter (held while unmeasured)
        self.zmp_error_m = np.where(measured, self.zmp_error_m
                                    + a * (np.nan_to_num(zmp) - self.zmp_error_m),
                                    self.zmp_error_m)
        tracking = np.where(measured, self.zmp_error_m - self.zmp_shift_m, 0.0)
        if not correct:
            return
        leak = 1.0 / p.leak_time_s
        rate = (p.zmp_gain_per_s * tracking - p.com_gain_per_s * self.com_error_m
                - leak * self.com_offset_m)
        new = np.clip(self.com_offset_m + rate * dt, -p.max_com_offset_m, p.max_com_offset_m)
        self.com_offset_rate_m_s = (new - self.com_offset_m) / dt
        self.com_offset_m = new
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
        self.ankle_rate_rad_s = (new_ankle - self.ankle_offset_rad) / dt
        self.ankle_offset_rad = new_ankle

    def foot_force_step(self, normal_force_n: np.ndarray, sole_xy_m: np.ndarray,
                        planned_zmp_m: np.ndarray, both_planned: np.ndarray) -> None:
        """The foot force difference control's tick (module docstring, 5), after
        :meth:`step` (it uses this tick's Δp_d). ``normal_force_n`` (n, 2 feet) measured
        [N]; ``sole_xy_m`` (n, 2 feet, 2) the planned soles, ``planned_zmp_m`` (n, 2) the
        plan's ZMP [m]; ``both_planned`` (n,): the plan keeps both feet on the ground."""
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
        dz = self.foot_height_difference_m
        rate = np.where(active, p.foot_force_gain_m_per_n_s * error, 0.0) - dz / p.leak_time_s
        limit = p.max_foot_height_difference_m
        new = np.clip(dz + rate * dt, -limit, limit)
        self.foot_height_difference_rate_m_s = (new - dz) / dt
        self.foot_height_difference_m = new
