"""The one interface every joint controller implements.

Controllers run on the control clock (every ``BusParams.cycle_s``) and know nothing about
MuJoCo: arrays in, arrays out, all of shape ``(n_sim, n_joint)``. The same object drives one
joint, the 12 leg joints, or 1 000 Monte Carlo samples at once.

Sign convention (docs/paper-readings.md §1): the tracking error is ``e = θ_d − θ_l`` and
every feedback term enters with a ``+K e``; a positive error raises the set-point.

Timing: at tick ``t`` the controller gets the absolute-encoder sample taken at ``t − T_sc``
(noisy) and the reference at two instants: ``ref_measured`` at ``t − T_sc`` (aligned with
the measurement, for the error) and ``ref_actuated`` at ``t + T_ca`` (when the command will
reach the driver, for feedforward: the delays are known, the reference is planned ahead).
Its command is the motor driver's set-point, joint side; the driver's inner loop
(:class:`rh2_sim.params.DriveParams`) tracks ``N·position`` on the motor encoder with
``N·velocity`` and ``N·acceleration`` as feedforward.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np

__all__ = ["Reference", "Observation", "DriveCommand", "JointController"]


@dataclass(frozen=True)
class Reference:
    """A reference sample: arrays of shape ``(n_sim, n_joint)``."""

    position_rad: np.ndarray
    velocity_rad_s: np.ndarray
    acceleration_rad_s2: np.ndarray


@dataclass(frozen=True)
class Observation:
    """What the controller knows at one tick."""

    time_s: float
    """Tick time t [s]."""
    link_position_rad: np.ndarray
    """Absolute encoder θ_l(t − T_sc) + noise [rad], shape (n_sim, n_joint)."""
    valid: np.ndarray
    """False where this tick's sample was lost (frame drop, frozen encoder): the controller
    must then hold its last valid input. Bool array, shape (n_sim, n_joint)."""
    ref_measured: Reference
    """Reference at the measurement instant t − T_sc."""
    ref_actuated: Reference
    """Reference at the actuation instant t + T_ca."""


@dataclass(frozen=True)
class DriveCommand:
    """Set-point for the motor driver, joint side, arrays of shape ``(n_sim, n_joint)``."""

    position_rad: np.ndarray
    """Position set-point v [rad]."""
    velocity_rad_s: np.ndarray
    """Velocity feedforward dv/dt [rad/s]."""
    acceleration_rad_s2: np.ndarray
    """Acceleration feedforward d²v/dt² [rad/s²]."""


@runtime_checkable
class JointController(Protocol):
    """A decentralised joint controller, vectorised over ``(n_sim, n_joint)``."""

    name: str
    """Short name used on the command line and in results (``"ipid"``, …)."""

    def reset(self, shape: tuple[int, int], dt_s: float) -> None:
        """Clear all internal state for arrays of ``shape``; ticks are ``dt_s`` apart."""
        ...

    def step(self, obs: Observation) -> DriveCommand:
        """Advance one tick and return the set-point to send over the bus."""
        ...
