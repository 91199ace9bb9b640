"""A controller run in error coordinates around the planned reference.

The drivers are position servos with the reference's velocity and acceleration as
feedforward: sent v = θ_d(t + T_ca) alone, the joint already follows θ_d up to the spring
deflection and the driver's lag. :class:`AroundReference` lets any controller work on the
deviation from that: it sees the measured tracking deviation ỹ = θ_l,meas − θ_d(t − T_sc)
with a zero reference and returns a correction u; the driver receives v = θ_d(t + T_ca) + u.

Why (measured, `docs/reproduction.md`): on a position servo the literal i-PID's
ultra-local model θ̇ = F + α v puts −α θ into F, which changes as fast as the joint moves;
the F̂ estimate, one window T/2 late, then lags by ≈ θ̇ T/2 and the swing knee lost degrees.
Around the reference F is the slowly varying part (spring deflection under load, driver
lag), which is what the ultra-local model assumes.
"""

from __future__ import annotations

import numpy as np

from rh2_sim.control.base import DriveCommand, JointController, Observation, Reference

__all__ = ["AroundReference"]


class AroundReference:
    """``v = θ_d(t + T_ca) + inner(ỹ, reference 0)``, feedforward θ̇_d, θ̈_d (t + T_ca)."""

    def __init__(self, inner: JointController):
        self.inner = inner
        self.name = inner.name

    def reset(self, shape: tuple[int, int], dt_s: float) -> None:
        self._zero = Reference(*(np.zeros(shape) for _ in range(3)))
        self.inner.reset(shape, dt_s)

    def step(self, obs: Observation) -> DriveCommand:
        dev = obs.link_position_rad - obs.ref_measured.position_rad
        cmd = self.inner.step(Observation(obs.time_s, dev, obs.valid, self._zero, self._zero))
        position = cmd.position_rad
        shape = np.shape(position)
        ra = obs.ref_actuated
        return DriveCommand(_shaped(ra.position_rad, shape) + position,
                            _shaped(ra.velocity_rad_s, shape),
                            _shaped(ra.acceleration_rad_s2, shape))


def _shaped(a: np.ndarray, shape: tuple[int, ...]) -> np.ndarray:
    """``a`` broadcast to ``shape`` (itself when it already has it: no view to build)."""
    return a if type(a) is np.ndarray and a.shape == shape else np.broadcast_to(a, shape)
