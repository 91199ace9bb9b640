"""``hlpid``: high-level PID on the absolute encoder (paper Sec. 4.2)."""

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

__all__ = ["HlpidGains", "HlpidController"]


@dataclass(frozen=True)
class HlpidGains:
    """Outer PID gains, for e and v in rad.

    Defaults: for the nominal joint (link on a c/J_l ≈ 667 s⁻² spring, ≈ 8 ms of loop
    delay) a position-only loop is unstable at the lightly damped 4.1 Hz resonance; the
    derivative term (K_D ω_l Q at resonance) is what damps it. K_P = 0.3, K_I = 8 s⁻¹,
    K_D = 0.02 s were the best of a coarse grid on a 40 Hz-driver, ζ_l = 0.01 test joint.
    """

    kp: float = 0.3
    """Proportional gain K_P [-]."""
    ki: float = 8.0
    """Integral gain K_I [1/s]."""
    kd: float = 0.02
    """Derivative gain K_D [s]."""
    derivative_window_s: float = 0.0072
    """Window T of the algebraic slope of e [s] (delay T/2)."""
    setpoint_rate: str = "reference"
    """Driver feedforward: ``"reference"`` (θ̇_d, θ̈_d at t + T_ca) or ``"setpoint"``
    (estimated dv/dt, d²v/dt²; :mod:`rh2_sim.control.setpoint_rate`)."""
    correction_limit_rad: float = math.inf
    """|v − θ_d(t + T_ca)| ≤ this [rad]; inf: none."""
    position_limit_rad: float = math.inf
    """|v| ≤ this [rad]; inf: none."""

    def __post_init__(self) -> None:
        check_gain("kp", self.kp)
        check_gain("ki", self.ki)
        check_gain("kd", self.kd)
        check_gain("derivative_window_s", self.derivative_window_s, positive=True)
        check_setpoint_rate(self.setpoint_rate)
        check_limit("correction_limit_rad", self.correction_limit_rad)
        check_limit("position_limit_rad", self.position_limit_rad)


class HlpidController:
    """``v = θ_d(t + T_ca) + K_P e + K_I ∫e + K_D ė``, ``e = θ_d(t − T_sc) − θ_l,meas``.

    The error pairs the measurement with the reference at the measurement instant; the
    reference term uses the actuation instant. ė is the algebraic (least-squares slope)
    derivative of e. (The paper prints v = PID(e) alone; with a position-controlled driver
    the reference must be added, otherwise the integrator has to carry the whole motion.)
    """

    name = "hlpid"

    def __init__(self, gains: HlpidGains | None = None):
        self.gains = self.default_gains() if gains is None else gains
        g = self.gains
        self._pid = PidCore(g.kp, g.ki, g.kd, g.derivative_window_s,
                            g.correction_limit_rad, g.position_limit_rad)
        self._hold = MeasurementHold()
        self._rate = make_rate(self.gains.setpoint_rate)
        self._shape: tuple[int, int] = (1, 1)

    @staticmethod
    def default_gains() -> HlpidGains:
        """The documented defaults."""
        return HlpidGains()

    @property
    def integral(self) -> np.ndarray:
        """Integrator state ∫e [rad·s], shape (n_sim, n_joint)."""
        return self._pid.integral

    def reset(self, shape: tuple[int, int], dt_s: float) -> None:
        """Clear the integrator, the differentiator and the held sample."""
        self._shape = (shape[0], shape[1])
        self._pid.reset(self._shape, dt_s)
        self._hold.reset()
        if self._rate is not None:
            self._rate.reset(dt_s)

    def feedforward(self, obs: Observation) -> np.ndarray:
        """The open-loop part of v [rad]: the reference at the actuation instant."""
        return np.broadcast_to(obs.ref_actuated.position_rad, self._shape).astype(float)

    def step(self, obs: Observation) -> DriveCommand:
        """One tick of the outer loop."""
        y = np.broadcast_to(self._hold(obs), self._shape)
        e = obs.ref_measured.position_rad - y
        ref = np.broadcast_to(obs.ref_actuated.position_rad, self._shape)
        v = self._pid.step(e, self.feedforward(obs), ref)
        return drive_command(v, obs.ref_actuated, self._rate)
