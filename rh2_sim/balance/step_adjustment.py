"""Step adjustment (capture-point stepping) of a pushed walk, on measured state only.

When the estimated DCM error e_ξ = ξ − ξ_ref (world x, y [m], the stabilizer's,
:mod:`rh2_sim.balance.law`) is larger than what the ankle strategy absorbs, the swing foot
lands where the DCM went (Englsberger et al. 2015; Khadiv et al. 2016): its foothold moves
by

    Δ = clip(K · dead(R(−ψ) e_ξ, θ), ±Δ_max),   dead(e, θ) = sign(e) · max(|e| − θ, 0) per axis,

in the trunk's axes (ψ the plan's trunk heading; K = diag(k_s, k_y), k_s
``step_adjustment_gain`` forward/backward, k_y ``step_adjustment_lateral_gain``
sideways, 0 by default; θ ``step_adjustment_threshold_m``, Δ_max
``max_step_adjustment_m``). The
sole moves relative to the trunk through the same joint-space correction as the heading
feedback's (:class:`~rh2_sim.balance.heading.HeadingLinearisation` ``sole_correction``:
δθ = J_leg⁻¹ (Δx, Δy, 0, 0, 0, 0)). Per foot f the adjustment a_f (trunk axes) moves

1. **during its swing** (plan time t₀ → t₁) by minimum jerk from what it held at lift-off
   to Δ (recomputed every tick from the current e_ξ, frozen from
   :data:`~rh2_sim.balance.heading.EARLY_CONTACT_FRACTION` of the swing on, so the last
   fifth only finishes the motion); a measured contact there (ankle F/T normal force above
   ``landing_contact_force_n``) ends it early; the other foot's is held;
2. **in the double support after it** (planned touchdown t₁ → the next lift-off; the
   last footstep: t₁ + its swing's duration) both feet's adjustments move together, by
   minimum jerk, by −a_L (a_L the landed foot's adjustment): the soles keep their
   relative pose (nothing squeezes them through the floor) and the trunk moves over both
   by a_L, so the landed foot's adjustment ends at zero and the other foot's at −a_L. The
   landed foot becomes the reference of the rest of the walk: the plan continues shifted by
   a_L with it (the next swing then carries the other foot from −a_L to its planned place
   relative to the trunk, i.e. shifted by a_L), and the CoM is planned relative to the foot
   where it actually stands, which is where the DCM went;
3. held otherwise.

With k_s = 0 (the default) nothing here runs (k_y alone does not switch it on). Nothing
here reads MuJoCo's state.
"""

from __future__ import annotations

import math

import numpy as np

from rh2_sim.balance.heading import EARLY_CONTACT_FRACTION, HeadingLinearisation
from rh2_sim.params.stabilizer import StabilizerParams

__all__ = ["StepAdjustment", "step_adjustment_m"]


def step_adjustment_m(dcm_error_m: np.ndarray, gain, threshold_m: float,
                      max_m: float) -> np.ndarray:
    """Δ [m], (2,): ``gain`` (a number, or (2,) per axis) times the DCM error (2,) [m]
    beyond ``threshold_m`` per axis, clipped to ±``max_m``."""
    e = np.asarray(dcm_error_m, dtype=float)
    dead = np.sign(e) * np.maximum(np.abs(e) - threshold_m, 0.0)
    return np.clip(np.asarray(gain, dtype=float) * dead, -max_m, max_m)


def _min_jerk(tau: float, duration_s: float) -> tuple[float, float]:
    """Minimum-jerk progress s(τ) [-] and its rate ds/dt [1/s] at τ ∈ [0, 1]."""
    return (tau**3 * (10.0 - 15.0 * tau + 6.0 * tau**2),
            30.0 * tau**2 * (1.0 - tau) ** 2 / duration_s)


class StepAdjustment:
    """The adjustments' state over one walk (module docstring). :meth:`step` once per
    control tick."""

    def __init__(self, lin: HeadingLinearisation, params: StabilizerParams):
        self.lin, self.params = lin, params
        self.reset()

    def reset(self) -> None:
        self.adjustment_m = np.zeros((2, 2))
        """a_f: per foot (left, right) the sole's (Δx, Δy) relative to the trunk [m]."""
        self.adjustment_rate_m_s = np.zeros((2, 2))
        self.landings: dict[int, np.ndarray] = {}
        """Per footstep index: the (Δx, Δy) [m] (trunk axes) its swing foot landed with."""
        self._held = np.zeros((2, 2))  # both feet's a_f when the current motion began
        self._target = np.zeros(2)  # the swing foot's target (frozen late in the swing)
        self._step = -1  # the footstep whose swing runs (or ran last)
        self._landed = True
        self._shift = np.zeros(2)  # the double support's transfer: a of the landed foot
        self._transfer = -1  # the footstep whose double-support transfer runs, or -1
        self._progress = 1.0  # s(τ) of the running transfer (1: none or done)
        self._jump = np.zeros(2)  # the estimate's frame step to hand over (trunk axes)

    def _phase_at(self, t_plan_s: float) -> tuple[str, int]:
        """("swing", k) inside footstep k's swing; ("transfer", k) in the double support
        after it (to the next lift-off); ("", -1) otherwise."""
        swings = self.lin.swings_s
        for k, (_, t0, t1) in enumerate(swings):
            if t0 <= t_plan_s < t1:
                return "swing", k
            end = swings[k + 1][1] if k + 1 < len(swings) else t1 + (t1 - t0)
            if t1 <= t_plan_s < end:
                return "transfer", k
        return "", -1

    def _transfer_window_s(self, k: int) -> tuple[float, float]:
        swings = self.lin.swings_s
        _, t0, t1 = swings[k]
        return t1, (swings[k + 1][1] if k + 1 < len(swings) else t1 + (t1 - t0))

    def step(self, measured_sample: int, dcm_error_m: np.ndarray, t_plan_s: float,
             foot_force_n: np.ndarray) -> None:
        """One tick at plan time ``t_plan_s`` [s]: ``dcm_error_m`` (2,) the stabilizer's
        DCM error (world axes) [m] at plan sample ``measured_sample``; ``foot_force_n``
        (2,) the ankle F/T normal forces [N]."""
        p = self.params
        self.adjustment_rate_m_s[:] = 0.0
        phase, k = self._phase_at(t_plan_s)
        if phase == "transfer":
            if not self._landed and self._step == k:  # touched down at the planned time
                self._land()
            if self._transfer != k:  # the double support after footstep k begins
                self._transfer = k
                self._held[:] = self.adjustment_m
                self._shift = self.landings.get(k, np.zeros(2)).copy()
                self._jump = self._jump - self._shift
            start, end = self._transfer_window_s(k)
            s, ds = _min_jerk((t_plan_s - start) / (end - start), end - start)
            self._progress = s
            self.adjustment_m[:] = self._held - s * self._shift
            self.adjustment_rate_m_s[:] = -ds * self._shift
            return
        if phase != "swing":
            return
        foot, t0, t1 = self.lin.swings_s[k]
        if k != self._step:  # lift-off of `foot`
            if self._transfer >= 0:  # the transfer before it ends where it should
                self.adjustment_m[:] = self._held - self._shift
            self._transfer, self._progress = -1, 1.0
            self._step, self._landed = k, False
            self._held[:] = self.adjustment_m
            self._target = self.adjustment_m[foot].copy()
        if self._landed:
            return
        tau = (t_plan_s - t0) / (t1 - t0)
        if tau >= EARLY_CONTACT_FRACTION and foot_force_n[foot] > p.landing_contact_force_n:
            self._land()  # an early touchdown: held from here to the transfer
            return
        if tau < EARLY_CONTACT_FRACTION:
            yaw = float(self.lin.trunk_yaw_rad[measured_sample])
            c, sn = math.cos(yaw), math.sin(yaw)
            ex, ey = (float(v) for v in np.asarray(dcm_error_m, dtype=float).reshape(2))
            local = (c * ex + sn * ey, -sn * ex + c * ey)  # world → trunk axes
            self._target = step_adjustment_m(
                np.array(local), (p.step_adjustment_gain, p.step_adjustment_lateral_gain),
                p.step_adjustment_threshold_m, p.max_step_adjustment_m)
        s, ds = _min_jerk(tau, t1 - t0)
        delta = self._target - self._held[foot]
        self.adjustment_m[foot] = self._held[foot] + s * delta
        self.adjustment_rate_m_s[foot] = ds * delta

    def _land(self) -> None:
        foot = self.lin.swings_s[self._step][0]
        self._landed = True
        self.landings[self._step] = self.adjustment_m[foot].copy()

    def estimate_shift_m(self, sample: int, loads_n: np.ndarray) -> np.ndarray:
        """What the estimator's CoM error and measured ZMP
        (:func:`~rh2_sim.balance.estimator.estimate_tick`, both force-weighted over the feet
        with w_f ∝ ``loads_n`` (2,) [N], equal when none is loaded) gain [m], (1, 2) (world
        axes), to be taken in the frame of the plan as the adjustments shifted it:
        Σ_f w_f a_f − (1 − s) a_L while the double support's transfer of a_L runs (s its
        minimum-jerk progress), Σ_f w_f a_f otherwise. The frame steps by −a_L when the
        transfer begins (:meth:`take_frame_step_m`), not during it: the transfer moves the
        trunk over the feet, not the plan."""
        l0, l1 = (float(v) for v in np.asarray(loads_n, dtype=float).reshape(2))
        total = l0 + l1
        w0, w1 = (l0 / total, l1 / total) if total > 0 else (0.5, 0.5)
        a = w0 * self.adjustment_m[0] + w1 * self.adjustment_m[1]
        ax, ay = a - (1.0 - self._progress) * self._shift
        return self._world(sample, ax, ay)

    def take_frame_step_m(self, sample: int) -> np.ndarray | None:
        """The step [m], (1, 2) (world axes) of :meth:`estimate_shift_m`'s frame since the
        last call (a transfer began: −a_L), or ``None``; the stabilizer moves its filtered
        CoM and ZMP errors by it, so the filters see no step."""
        if not self._jump.any():
            return None
        jump, self._jump = self._jump, np.zeros(2)
        return self._world(sample, *jump)

    def _world(self, sample: int, ax: float, ay: float) -> np.ndarray:
        yaw = float(self.lin.trunk_yaw_rad[sample])
        c, sn = math.cos(yaw), math.sin(yaw)
        return np.array([[c * ax - sn * ay, sn * ax + c * ay]])  # trunk → world axes

    def joint_offsets(self, sample: int) -> tuple[np.ndarray, np.ndarray]:
        """The joint offset [rad] of the adjustments at plan sample ``sample`` and its rate
        [rad/s], each (n_joint,)."""
        m = self.lin.sole_correction[sample][:, :2]  # (2 feet, x y, n_joint)
        return (np.einsum("fa,faj->j", self.adjustment_m, m),
                np.einsum("fa,faj->j", self.adjustment_rate_m_s, m))
