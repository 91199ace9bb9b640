"""``hlpid``: high-level PID on the absolute encoder (paper Sec. 4.2)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rh2_sim.control.base import DriveCommand, Observation
from rh2_sim.control.feedback import FeedbackController, SetpointGains
from rh2_sim.control.limits import PidCore, check_gain
from rh2_sim.control.spec import ControllerSpec

__all__ = ["HlpidGains", "HlpidController", "SPEC", "PID_BOUNDS"]

PID_BOUNDS = {"kp": (0.01, 5.0), "ki": (0.01, 50.0), "kd": (1e-4, 0.1)}
"""Tuning box of K_P [-], K_I [1/s], K_D [s] (``hlpid`` and ``pidff``)."""


@dataclass(frozen=True)
class HlpidGains(SetpointGains):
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
    """Driver feedforward: ``"reference"`` (default) or ``"setpoint"``."""

    def check(self) -> None:
        check_gain("kp", self.kp)
        check_gain("ki", self.ki)
        check_gain("kd", self.kd)
        check_gain("derivative_window_s", self.derivative_window_s, positive=True)


class HlpidController(FeedbackController):
    """``v = θ_d(t + T_ca) + K_P e + K_I ∫e + K_D ė``, ``e = θ_d(t − T_sc) − θ_l,meas``.

    The error pairs the measurement with the reference at the measurement instant; the
    reference term uses the actuation instant. ė is the algebraic (least-squares slope)
    derivative of e. (The paper prints v = PID(e) alone; with a position-controlled driver
    the reference must be added, otherwise the integrator has to carry the whole motion.)
    """

    name = "hlpid"
    gains_cls = HlpidGains

    def __init__(self, gains: HlpidGains | None = None):
        super().__init__(gains)
        g = self.gains
        self._pid = PidCore(g.kp, g.ki, g.kd, g.derivative_window_s,
                            g.correction_limit_rad, g.position_limit_rad)

    @property
    def integral(self) -> np.ndarray:
        """Integrator state ∫e [rad·s], shape (n_sim, n_joint)."""
        return self._pid.integral

    def reset_state(self, dt_s: float) -> None:
        """Clear the integrator and the differentiator."""
        self._pid.reset(self._shape, dt_s)

    def feedforward(self, obs: Observation) -> np.ndarray:
        """The open-loop part of v [rad]: the reference at the actuation instant."""
        return np.broadcast_to(obs.ref_actuated.position_rad, self._shape).astype(float)

    def step(self, obs: Observation) -> DriveCommand:
        """One tick of the outer loop."""
        e = obs.ref_measured.position_rad - self.measurement(obs)
        v = self._pid.step(e, self.feedforward(obs), self.reference_actuated(obs))
        return self.command(v, obs)


SPEC = ControllerSpec(
    name="hlpid", controller_cls=HlpidController, gains_cls=HlpidGains, color="tab:orange",
    description="high-level PID on the absolute encoder around the reference (paper Sec. 4.2)",
    tuning_bounds=PID_BOUNDS)
