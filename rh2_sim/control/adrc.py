"""``adrc``: linear active disturbance rejection control (Gao), beyond the paper.

Model ``θ_l'' = f + b0 v`` with the total disturbance f as an extended state. A discrete
extended state observer (ESO) in current-estimator form tracks z = (θ_l, θ̇_l, f):

``z̄_k = Φ ẑ_{k−1} + Γ v_{k−1−d}``, ``ẑ_k = z̄_k + L (y_k − z̄_{k,1})``,

Φ the exact discretisation of the chain of three integrators, Γ = b0 (dt²/2, dt, 0), and L
placing the three poles of the error dynamics ``(I − L C) Φ`` at ``exp(−ω_o dt)`` (discrete
bandwidth parameterisation, Miklosovic–Radke–Gao 2006). Control law (signs:
docs/paper-readings.md §1):

``v = [ω_c² (θ_d − ẑ₁) + 2 ω_c (θ̇_d − ẑ₂) + θ̈_d(t + T_ca) − ẑ₃] / b0``,

with θ_d, θ̇_d at the measurement instant. The ESO is fed the saturated command, so
saturation cannot wind it up.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from rh2_sim.control.base import DriveCommand, Observation
from rh2_sim.control.limits import (
    MeasurementHold,
    check_gain,
    check_limit,
    check_setpoint_rate,
    drive_command,
    make_rate,
    saturate,
)
from rh2_sim.errors import ParameterError
from rh2_sim.estimation import CausalFir

__all__ = ["AdrcGains", "AdrcController", "eso_gain"]


@dataclass(frozen=True)
class AdrcGains:
    """Bandwidth-parameterised linear ADRC.

    Defaults: b0 of the order of c/J_l ≈ 667 s⁻² (Table 2); ω_c = 15 rad/s, below the link
    resonance; ω_o = 8 ω_c. A coarse grid on a ζ_l = 0.01 test joint preferred b0 = 1000.
    """

    b0: float = 1000.0
    """Input gain b0 [1/s²] of the model θ'' = f + b0 v."""
    controller_bandwidth_rad_s: float = 15.0
    """ω_c [rad/s]."""
    observer_bandwidth_rad_s: float = 120.0
    """ω_o [rad/s]."""
    input_delay_ticks: int = 0
    """Extra ticks d between a command and the ESO step it enters [-]."""
    setpoint_rate: str = "setpoint"
    """Driver feedforward: ``"reference"`` (θ̇_d, θ̈_d at t + T_ca) or ``"setpoint"``
    (estimated dv/dt, d²v/dt²; :mod:`rh2_sim.control.setpoint_rate`)."""
    correction_limit_rad: float = math.inf
    """|v − θ_d(t + T_ca)| ≤ this [rad]; inf: none."""
    position_limit_rad: float = math.inf
    """|v| ≤ this [rad]; inf: none."""

    def __post_init__(self) -> None:
        check_gain("b0", self.b0, positive=True)
        check_gain("controller_bandwidth_rad_s", self.controller_bandwidth_rad_s, positive=True)
        check_gain("observer_bandwidth_rad_s", self.observer_bandwidth_rad_s, positive=True)
        if isinstance(self.input_delay_ticks, bool) or not isinstance(self.input_delay_ticks,
                                                                      int) \
                or self.input_delay_ticks < 0:
            raise ParameterError("input_delay_ticks", self.input_delay_ticks, "an integer >= 0")
        check_setpoint_rate(self.setpoint_rate)
        check_limit("correction_limit_rad", self.correction_limit_rad)
        check_limit("position_limit_rad", self.position_limit_rad)


def eso_gain(omega_o_rad_s: float, dt_s: float) -> tuple[np.ndarray, np.ndarray]:
    """(Φ, L): transition matrix and current-estimator gain, poles at exp(−ω_o dt)."""
    phi = np.array([[1.0, dt_s, 0.5 * dt_s**2], [0.0, 1.0, dt_s], [0.0, 0.0, 1.0]])
    c_phi = np.array([1.0, 0.0, 0.0]) @ phi
    obs_mat = np.vstack([c_phi, c_phi @ phi, c_phi @ phi @ phi])  # observability of (Φ, CΦ)
    beta = math.exp(-omega_o_rad_s * dt_s)
    char = np.poly(np.full(3, beta))  # (z − β)³
    p_phi = sum(ci * np.linalg.matrix_power(phi, 3 - i) for i, ci in enumerate(char))
    gain = p_phi @ np.linalg.solve(obs_mat, np.eye(3)[:, 2])  # Ackermann
    return phi, gain


class AdrcController:
    """Linear ADRC on the absolute encoder; vectorised over (n_sim, n_joint)."""

    name = "adrc"

    def __init__(self, gains: AdrcGains | None = None):
        self.gains = AdrcGains() if gains is None else gains
        self._hold = MeasurementHold()
        self._rate = make_rate(self.gains.setpoint_rate)
        self._shape: tuple[int, int] = (1, 1)
        self._z: np.ndarray | None = None
        self._v_prev = np.zeros((1, 1))
        self._phi = np.eye(3)
        self._gain = np.zeros(3)
        self._gamma = np.zeros(3)
        self._u = CausalFir(np.eye(self.gains.input_delay_ticks + 1)[-1])

    @property
    def state(self) -> np.ndarray:
        """ESO estimate (θ_l [rad], θ̇_l [rad/s], f [rad/s²]), shape (3, n_sim, n_joint)."""
        return np.zeros((3, *self._shape)) if self._z is None else self._z.copy()

    def reset(self, shape: tuple[int, int], dt_s: float) -> None:
        """Rebuild the ESO for ``dt_s`` and clear its state."""
        self._shape = (shape[0], shape[1])
        self._phi, self._gain = eso_gain(self.gains.observer_bandwidth_rad_s, dt_s)
        self._gamma = self.gains.b0 * np.array([0.5 * dt_s**2, dt_s, 0.0])
        self._hold.reset()
        if self._rate is not None:
            self._rate.reset(dt_s)
        self._u.reset()
        self._z = None

    def step(self, obs: Observation) -> DriveCommand:
        """Correct the ESO with this tick's sample, then compute the set-point."""
        g = self.gains
        y = np.broadcast_to(self._hold(obs), self._shape).astype(float)
        if self._z is None:  # at rest on the first sample: θ'' = 0 = f + b0 θ  (v = θ)
            self._z = np.stack([y, np.zeros_like(y), -g.b0 * y])
            self._u.update(y)
        else:
            u = self._u.update(self._v_prev)
            self._z = np.tensordot(self._phi, self._z, axes=(1, 0)) + self._gamma[:, None,
                                                                                  None] * u
        self._z = self._z + self._gain[:, None, None] * (y - self._z[0])
        wc = g.controller_bandwidth_rad_s
        ref = obs.ref_measured
        v = (wc * wc * (ref.position_rad - self._z[0]) + 2.0 * wc * (ref.velocity_rad_s
             - self._z[1]) + obs.ref_actuated.acceleration_rad_s2 - self._z[2]) / g.b0
        ref_pos = np.broadcast_to(obs.ref_actuated.position_rad, self._shape)
        v = saturate(v, ref_pos, g.correction_limit_rad, g.position_limit_rad)
        self._v_prev = v
        return drive_command(v, obs.ref_actuated, self._rate)
