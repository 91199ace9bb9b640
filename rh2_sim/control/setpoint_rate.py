"""Driver feedforward consistent with the set-point actually sent.

The driver tracks ``r = N v`` with ``N dv/dt`` and ``N d²v/dt²`` as feedforward
(:mod:`rh2_sim.control.base`). Sending the *reference's* derivatives is right only while
v ≈ θ_d. Controllers that invert the spring–link dynamics (PID+FF, ν = 2 i-PID, ADRC) send
``v ≈ θ_d (1 − J_l ω²/c)``, which at 5 Hz is −0.48 θ_d: the reference's velocity then has the
wrong sign and twice the size, and the driver's velocity loop fights the motion with volts
the motor does not have. :class:`SetpointRate` estimates dv/dt and d²v/dt² of the sent
set-point instead: a least-squares quadratic through the last ``n`` commands, differentiated
at the newest one (no lag on quadratics; on a sine of period P the bias is O((n dt / P)²)).
"""

from __future__ import annotations

import numpy as np

from rh2_sim.errors import ParameterError
from rh2_sim.estimation import CausalFir

__all__ = ["SETPOINT_RATE_SOURCES", "SetpointRate", "endpoint_quadratic_weights"]

SETPOINT_RATE_SOURCES = ("reference", "setpoint")
"""Where the driver feedforward comes from: the reference's derivatives at t + T_ca, or the
estimated derivatives of the set-point v."""


def endpoint_quadratic_weights(n: int, dt_s: float) -> tuple[np.ndarray, np.ndarray]:
    """Weights (newest first) of dv/dt [1/s] and d²v/dt² [1/s²] at the newest of n samples."""
    if n < 3:
        raise ParameterError("setpoint_rate_samples", n, "an integer >= 3")
    tau = -np.arange(n) * dt_s
    vander = np.vander(tau, 3, increasing=True)  # columns 1, τ, τ²
    pinv = np.linalg.pinv(vander)
    return pinv[1], 2.0 * pinv[2]


class SetpointRate:
    """Causal dv/dt, d²v/dt² of a set-point sequence, vectorised over any shape."""

    def __init__(self, n_samples: int = 4):
        self.n_samples = int(n_samples)
        self._vel: CausalFir | None = None
        self._acc: CausalFir | None = None
        self._dt_s = 0.0

    def reset(self, dt_s: float) -> None:
        """Forget the history; ticks are ``dt_s`` apart."""
        w_vel, w_acc = endpoint_quadratic_weights(self.n_samples, dt_s)
        self._vel, self._acc = CausalFir(w_vel), CausalFir(w_acc)

    def update(self, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Push this tick's set-point [rad]; return (dv/dt [rad/s], d²v/dt² [rad/s²])."""
        if self._vel is None or self._acc is None:
            raise RuntimeError("SetpointRate.update before reset")
        return self._vel.update(v), self._acc.update(v)
