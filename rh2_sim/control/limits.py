"""Shared pieces of the feedback controllers: set-point limits, anti-windup PID, sample hold.

Saturation (every controller): the set-point v is clipped first to
``[θ_d − correction_limit_rad, θ_d + correction_limit_rad]`` around the reference at the
actuation instant θ_d(t + T_ca), then to the absolute range
``[−position_limit_rad, position_limit_rad]`` (the absolute limit wins). Both default to
``inf`` (no limit).

Anti-windup: conditional integration — the integrator does not integrate an error that
would push an already saturated output further into saturation — and a clamp
``|K_I ∫e| ≤ correction_limit_rad``.

Invalid samples: where ``obs.valid`` is False the measurement is replaced by the last valid
one (before any valid sample: by the reference at the measurement instant, i.e. zero error);
everything downstream runs as usual on that held input.
"""

from __future__ import annotations

import math

import numpy as np

from rh2_sim.control.base import DriveCommand, Observation, Reference
from rh2_sim.errors import ParameterError
from rh2_sim.estimation import AlgebraicDifferentiator

__all__ = [
    "check_gain",
    "check_limit",
    "check_delay_ticks",
    "saturate",
    "drive_command",
    "MeasurementHold",
    "check_setpoint_rate",
    "make_rate",
    "PidCore",
    "readonly_view",
]


def check_gain(field: str, value: object, *, positive: bool = False) -> float:
    """Return ``value`` as float; raise unless finite and ≥ 0 (> 0 if ``positive``)."""
    if isinstance(value, bool) or not isinstance(value, int | float) \
            or not math.isfinite(value) or value < 0 or (positive and value == 0):
        raise ParameterError(field, value, "a finite number " + ("> 0" if positive else ">= 0"))
    return float(value)


def check_limit(field: str, value: object) -> float:
    """Return ``value``; raise unless it is a number > 0 (``inf`` allowed: no limit)."""
    if isinstance(value, bool) or not isinstance(value, int | float) \
            or math.isnan(value) or value <= 0:
        raise ParameterError(field, value, "a number > 0, or inf for no limit")
    return float(value)


def check_delay_ticks(value: object, field: str = "input_delay_ticks") -> int:
    """Return ``value``; raise unless it is an integer >= 0 (not a bool) [ticks]."""
    if isinstance(value, bool) or not isinstance(value, int) or value < 0:
        raise ParameterError(field, value, "an integer >= 0")
    return value


def saturate(v: np.ndarray, reference: np.ndarray, correction_limit_rad: float,
             position_limit_rad: float) -> np.ndarray:
    """Clip v around ``reference`` by the correction limit, then by the absolute limit [rad].

    Infinite limits clip nothing and are skipped (the default: no limit)."""
    if math.isfinite(correction_limit_rad):
        v = np.clip(v, reference - correction_limit_rad, reference + correction_limit_rad)
    if math.isfinite(position_limit_rad):
        v = np.clip(v, -position_limit_rad, position_limit_rad)
    return v


def check_setpoint_rate(value: object) -> str:
    """Return ``value``; raise unless it is one of :data:`SETPOINT_RATE_SOURCES`."""
    from rh2_sim.control.setpoint_rate import SETPOINT_RATE_SOURCES

    if value not in SETPOINT_RATE_SOURCES:
        raise ParameterError("setpoint_rate", value, "one of " + ", ".join(SETPOINT_RATE_SOURCES))
    return str(value)


def make_rate(source: str):
    """A :class:`SetpointRate` for ``"setpoint"``, None for ``"reference"``."""
    from rh2_sim.control.setpoint_rate import SetpointRate

    return SetpointRate() if source == "setpoint" else None


def readonly_view(a: np.ndarray, shape: tuple[int, ...]) -> np.ndarray:
    """``a`` as a read-only array of ``shape`` sharing its memory: ``np.broadcast_to``'s
    result, built without its checks when ``a`` already is an array of that shape (a plain
    read-only view, ≈ 0.4 instead of ≈ 2.5 µs; the controllers make several per tick)."""
    if type(a) is np.ndarray and a.shape == shape:
        view = a.view()
        view.flags.writeable = False
        return view
    return np.broadcast_to(a, shape)


def drive_command(v: np.ndarray, ref_actuated: Reference, rate=None) -> DriveCommand:
    """Set-point v [rad] with a velocity and acceleration feedforward.

    Without ``rate`` the feedforward is the reference's derivatives at t + T_ca: right while
    v ≈ θ_d(t + T_ca), and noise-free. With a :class:`~rh2_sim.control.setpoint_rate.
    SetpointRate` it is the estimated derivatives of v itself (controllers whose v departs
    from θ_d, e.g. by inverting the spring–link dynamics).
    """
    shape = np.shape(v)
    if rate is not None:
        vel, acc = rate.update(v)
        return DriveCommand(position_rad=v, velocity_rad_s=vel, acceleration_rad_s2=acc)
    # read-only broadcast views: the loop copies the command into its own buffers
    return DriveCommand(
        position_rad=v,
        velocity_rad_s=readonly_view(ref_actuated.velocity_rad_s, shape),
        acceleration_rad_s2=readonly_view(ref_actuated.acceleration_rad_s2, shape),
    )


class MeasurementHold:
    """Replace invalid samples by the last valid one, shape (n_sim, n_joint)."""

    def __init__(self) -> None:
        self._last: np.ndarray | None = None

    def reset(self) -> None:
        """Forget the last valid sample."""
        self._last = None

    def __call__(self, obs: Observation) -> np.ndarray:
        """Return the link position to use this tick [rad]."""
        y = np.asarray(obs.link_position_rad, dtype=float)
        valid = np.asarray(obs.valid, dtype=bool)
        if self._last is None:
            self._last = np.broadcast_to(obs.ref_measured.position_rad, y.shape).astype(float)
        self._last = np.where(valid, y, self._last)
        return self._last.copy()


class PidCore:
    """``v = base + K_P e + K_I ∫e + K_D ė``, saturated, with conditional integration.

    ė is the algebraic slope of e over ``derivative_window_s`` (delay half the window);
    gains: K_P [-], K_I [1/s], K_D [s] for v and e in rad.
    """

    def __init__(self, kp: float, ki: float, kd: float, derivative_window_s: float,
                 correction_limit_rad: float, position_limit_rad: float):
        self.kp, self.ki, self.kd = kp, ki, kd
        self.correction_limit_rad = correction_limit_rad
        self.position_limit_rad = position_limit_rad
        self._diff = AlgebraicDifferentiator(window_s=derivative_window_s)
        self.integral = np.zeros((1, 1))
        self._dt_s = 0.0

    def reset(self, shape: tuple[int, int], dt_s: float) -> None:
        """Zero the integrator (shape ``shape``) and the differentiator."""
        self.integral = np.zeros(shape)
        self._dt_s = dt_s
        self._diff.reset(dt_s)

    def step(self, e: np.ndarray, base: np.ndarray, reference: np.ndarray) -> np.ndarray:
        """Return the saturated set-point [rad] for error ``e`` and unsaturated ``base``."""
        de = self._diff.update(e) if self.kd != 0.0 else 0.0
        fixed = base + self.kp * e + self.kd * de
        trial = self.integral + e * self._dt_s
        if self.ki == 0.0:
            integral = trial  # nothing pushes: no wind-up to stop (no trial output needed)
        elif not (math.isfinite(self.correction_limit_rad)
                  or math.isfinite(self.position_limit_rad)):
            integral = trial  # no limit: the output is never saturated, nothing winds up
        else:
            v_try = fixed + self.ki * trial
            v_sat = saturate(v_try, reference, self.correction_limit_rad,
                             self.position_limit_rad)
            push = self.ki * e
            windup = ((v_try > v_sat) & (push > 0)) | ((v_try < v_sat) & (push < 0))
            integral = np.where(windup, self.integral, trial)
        if self.ki > 0.0 and math.isfinite(self.correction_limit_rad):
            bound = self.correction_limit_rad / self.ki
            integral = np.clip(integral, -bound, bound)
        self.integral = integral
        return saturate(fixed + self.ki * integral, reference, self.correction_limit_rad,
                        self.position_limit_rad)
