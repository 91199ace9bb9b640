"""``pid``: no absolute sensor — the motor driver's inner loop alone (paper Sec. 4.1)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from rh2_sim.control.base import DriveCommand, Observation
from rh2_sim.control.limits import check_limit, saturate
from rh2_sim.control.spec import ControllerSpec

__all__ = ["PidGains", "PidController", "SPEC"]


@dataclass(frozen=True)
class PidGains:
    """The outer layer has no gains: only the set-point limit and the feedforward switch."""

    position_limit_rad: float = math.inf
    """Absolute set-point limit |v| ≤ this [rad]; inf: none."""
    feedforward: bool = True
    """Send the reference's velocity and acceleration as the driver's feedforward."""

    def __post_init__(self) -> None:
        check_limit("pid.position_limit_rad", self.position_limit_rad)


class PidController:
    """Send the reference at the actuation instant t + T_ca as the driver's set-point.

    ``v = θ_d(t + T_ca)``, ``dv/dt = θ̇_d(t + T_ca)``, ``d²v/dt² = θ̈_d(t + T_ca)``; the
    driver's PID on the motor encoder (Siciliano, docs/paper-readings.md §4) does all the work,
    and the absolute encoder is ignored. Stateless.
    """

    name = "pid"

    def __init__(self, gains: PidGains | None = None):
        self.gains = PidGains() if gains is None else gains
        self._shape: tuple[int, int] = (1, 1)

    def reset(self, shape: tuple[int, int], dt_s: float) -> None:
        """Nothing to clear; remembers the shape."""
        self._shape = (shape[0], shape[1])

    def step(self, obs: Observation) -> DriveCommand:
        """Return the reference at the actuation instant, clipped by the absolute limit."""
        ref = obs.ref_actuated
        pos = np.broadcast_to(ref.position_rad, self._shape).astype(float)
        v = saturate(pos, pos, math.inf, self.gains.position_limit_rad)
        scale = 1.0 if self.gains.feedforward else 0.0
        return DriveCommand(
            position_rad=v,
            velocity_rad_s=scale * np.broadcast_to(ref.velocity_rad_s, self._shape),
            acceleration_rad_s2=scale * np.broadcast_to(ref.acceleration_rad_s2, self._shape),
        )


SPEC = ControllerSpec(
    name="pid", controller_cls=PidController, gains_cls=PidGains, color="tab:gray",
    description="no absolute sensor: the reference sent to the motor driver's own PID "
                "(paper Sec. 4.1)")
