"""The drivers' law at the control ticks, on arrays: joint-side set-points to the motor-side
controls, and the voltage the driver demands for the command in effect (the Siciliano loop
of :mod:`rh2_sim.plant.motor_map`, which MuJoCo's dcmotor applies at every physics step).

One implementation for one plant (:class:`~rh2_sim.plant.Plant`, its rows) and for many
plants stepped together (:class:`~rh2_sim.simulation.batch_stepper.BatchStepper`, the laws
of its members stacked row-wise, :meth:`DriverLaw.stack`): element-wise, so a row's numbers
do not depend on the rows beside it.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field, fields

import numpy as np

__all__ = ["DriverLaw"]


@dataclass(frozen=True)
class DriverLaw:
    """Per-drive constants of the law, each shaped (n_sim, n_joint); voltages MuJoCo side
    (s × the physical voltage, :mod:`rh2_sim.plant.motor_map`)."""

    gear_ratio: np.ndarray
    """N [-]."""
    ff_accel_gain: np.ndarray
    ff_velocity_gain: np.ndarray
    kp: np.ndarray
    ki: np.ndarray
    kd: np.ndarray
    r_over_k: np.ndarray
    """R/K of the voltage law."""
    motor_constant: np.ndarray
    """K of the voltage law."""
    voltage_limit: np.ndarray
    """The clamp |V'| ≤ this."""
    supply_scaled: np.ndarray
    """s E: u_m = V' / (s E)."""
    has_integrator: np.ndarray
    """True where the driver has an integral term (its state is then read)."""

    _neg_voltage_limit: np.ndarray = field(init=False, repr=False, compare=False)
    _all_integrators: bool = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "_neg_voltage_limit", -self.voltage_limit)
        object.__setattr__(self, "_all_integrators", bool(np.all(self.has_integrator)))

    @classmethod
    def stack(cls, laws: Sequence[DriverLaw]) -> DriverLaw:
        """The laws of several plants, rows concatenated in order."""
        return cls(**{f.name: np.concatenate([getattr(law, f.name) for law in laws], axis=0)
                      for f in fields(cls) if f.init})

    def controls(self, position_rad: np.ndarray, velocity_rad_s: np.ndarray,
                 acceleration_rad_s2: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Motor-side controls (r, ṙ, u_ff) of joint-side set-points v, dv/dt, d²v/dt²: the
        driver tracks r = N v with N dv/dt and N d²v/dt² as feedforward."""
        n = self.gear_ratio
        vel = n * velocity_rad_s
        return (n * position_rad, vel,
                self.ff_accel_gain * n * acceleration_rad_s2 + self.ff_velocity_gain * vel)

    def integrator(self, state: np.ndarray) -> np.ndarray:
        """The integral state where the driver has one, 0 elsewhere."""
        if self._all_integrators:
            return state
        return np.where(self.has_integrator, state, 0.0)

    def voltage_demand(self, controls: np.ndarray, motor_rad: np.ndarray,
                       motor_rad_s: np.ndarray, integral: np.ndarray) -> np.ndarray:
        """``V' = (R/K) τ_cmd + K θ̇_m`` with ``τ_cmd = kp (r − θ_m) + kd (ṙ − θ̇_m) + ki ∫e
        + u_ff``, before the clamp. ``controls``: (r, ṙ, u_ff) in effect, (3, n_sim,
        n_joint); ``integral``: from :meth:`integrator`."""
        tau = (self.kp * (controls[0] - motor_rad) + self.kd * (controls[1] - motor_rad_s)
               + self.ki * integral + controls[2])
        return self.r_over_k * tau + self.motor_constant * motor_rad_s

    def modulation(self, demand_v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """u_m = V'/(s E) after the clamp |V'| ≤ ``voltage_limit`` [-], and where it
        clamps."""
        clamped = np.abs(demand_v) >= self.voltage_limit
        v = np.minimum(np.maximum(demand_v, self._neg_voltage_limit),
                       self.voltage_limit)  # np.clip, less overhead
        return v / self.supply_scaled, clamped
