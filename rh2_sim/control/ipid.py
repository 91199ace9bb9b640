"""``ipid``: intelligent PID on the ultra-local model θ_l' = F + α v (Eq. 8–10, 16)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from rh2_sim.control.base import DriveCommand, Observation
from rh2_sim.control.limits import (
    MeasurementHold,
    PidCore,
    check_gain,
    check_limit,
    check_setpoint_rate,
    drive_command,
    make_rate,
)
from rh2_sim.errors import ParameterError
from rh2_sim.estimation import F_ESTIMATOR_FORMS, UltraLocalEstimator

__all__ = ["IpidGains", "IpidController"]


@dataclass(frozen=True)
class IpidGains:
    """i-PID gains (ν = 1), for v and e in rad.

    Defaults: −F̂/α re-injects the bump-averaged past command minus θ̂̇/α, a loop with gain
    ≈ 1/(α τ_w), τ_w ≈ T/2 + dt the kernel's mean lag: it is stable only for α τ_w > 1,
    so α = 200 s⁻¹ (> 1/8.4 ms). ė = −α K_P e then puts the error pole at α K_P = 20 rad/s
    (K_P = 0.1) and K_I = 0.5 s⁻¹ a slow integral. On a lightly damped joint (ζ_l ≈ 0.01)
    no grid point was stable: ν = 1 cannot damp the spring–link resonance.
    """

    alpha: float = 200.0
    """α [1/s]: gain of v in the ultra-local model."""
    window_s: float = 0.012
    """Window T of the F estimator and of ė [s] (delay T/2)."""
    kp: float = 0.1
    """K_P [-]."""
    ki: float = 0.5
    """K_I [1/s]."""
    kd: float = 0.0
    """K_D [s]."""
    estimator: str = "integral"
    """F estimator: ``"integral"`` (docs/paper-readings.md §3, default) or ``"derivative"``
    (θ̂^(ν) − α v with v taken at the estimator's delay T/2)."""
    input_delay_ticks: int = 0
    """Extra ticks between a command and the interval it is paired with in F̂ [-]."""
    setpoint_rate: str = "setpoint"
    """Driver feedforward: ``"reference"`` (θ̇_d, θ̈_d at t + T_ca) or ``"setpoint"``
    (estimated dv/dt, d²v/dt²; :mod:`rh2_sim.control.setpoint_rate`)."""
    correction_limit_rad: float = math.inf
    """|v − θ_d(t + T_ca)| ≤ this [rad]; inf: none."""
    position_limit_rad: float = math.inf
    """|v| ≤ this [rad]; inf: none."""

    def __post_init__(self) -> None:
        check_gain("alpha", self.alpha, positive=True)
        check_gain("window_s", self.window_s, positive=True)
        check_gain("kp", self.kp)
        check_gain("ki", self.ki)
        check_gain("kd", self.kd)
        if self.estimator not in F_ESTIMATOR_FORMS:
            raise ParameterError("estimator", self.estimator,
                                 "one of " + ", ".join(F_ESTIMATOR_FORMS))
        if isinstance(self.input_delay_ticks, bool) or not isinstance(self.input_delay_ticks,
                                                                      int) \
                or self.input_delay_ticks < 0:
            raise ParameterError("input_delay_ticks", self.input_delay_ticks, "an integer >= 0")
        check_setpoint_rate(self.setpoint_rate)
        check_limit("correction_limit_rad", self.correction_limit_rad)
        check_limit("position_limit_rad", self.position_limit_rad)


class IpidController:
    """``v = (θ_d^(ν)(t + T_ca) − F̂)/α + K_P e + K_I ∫e + K_D ė``, e = θ_d(t − T_sc) − θ_l.

    F̂ is re-estimated every tick from the last window of held measurements and of the
    commands actually sent (after saturation), so saturation cannot wind F̂ up. With
    θ_l^(ν) = F + α v the loop gives e^(ν) = −α(K_P e + K_I ∫e + K_D ė) (signs:
    docs/paper-readings.md §1).
    """

    name = "ipid"
    nu = 1

    def __init__(self, gains: IpidGains | None = None):
        self.gains = self.default_gains() if gains is None else gains
        g = self.gains
        self._pid = PidCore(g.kp, g.ki, g.kd, g.window_s, g.correction_limit_rad,
                            g.position_limit_rad)
        self._f = UltraLocalEstimator(self.nu, g.alpha, g.window_s, form=g.estimator,
                                      input_delay_ticks=g.input_delay_ticks)
        self._hold = MeasurementHold()
        self._rate = make_rate(self.gains.setpoint_rate)
        self._shape: tuple[int, int] = (1, 1)
        self._v_prev: np.ndarray | None = None
        self.f_hat = np.zeros((1, 1))
        """Last F̂ [rad/s^ν], shape (n_sim, n_joint)."""

    @staticmethod
    def default_gains() -> IpidGains:
        """The documented defaults."""
        return IpidGains()

    @property
    def integral(self) -> np.ndarray:
        """Integrator state ∫e [rad·s]."""
        return self._pid.integral

    def reset(self, shape: tuple[int, int], dt_s: float) -> None:
        """Clear the estimator window, integrator, differentiator and held sample."""
        self._shape = (shape[0], shape[1])
        self._pid.reset(self._shape, dt_s)
        self._f.reset(dt_s)
        self._hold.reset()
        if self._rate is not None:
            self._rate.reset(dt_s)
        self._v_prev = None
        self.f_hat = np.zeros(self._shape)

    def _reference_derivative(self, obs: Observation) -> np.ndarray:
        return obs.ref_actuated.velocity_rad_s

    def step(self, obs: Observation) -> DriveCommand:
        """One tick: estimate F, invert the ultra-local model, add the PID."""
        y = np.broadcast_to(self._hold(obs), self._shape).astype(float)
        v_prev = y if self._v_prev is None else self._v_prev  # at rest: v = θ_l
        self.f_hat = self._f.update(y, v_prev)
        base = (self._reference_derivative(obs) - self.f_hat) / self.gains.alpha
        e = obs.ref_measured.position_rad - y
        ref = np.broadcast_to(obs.ref_actuated.position_rad, self._shape)
        v = self._pid.step(e, base, ref)
        self._v_prev = v
        return drive_command(v, obs.ref_actuated, self._rate)
