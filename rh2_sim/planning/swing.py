"""Swing-foot trajectory: polynomial lift-off → apex → touchdown.

Horizontal motion follows the minimum-jerk quintic ``s(τ) = 10τ³ − 15τ⁴ + 6τ⁵``; the
vertical motion adds the sextic bump ``64 h τ³(1 − τ)³``; the yaw about the vertical
follows the same quintic from the lift-off foothold's yaw to the touchdown's. All have zero
velocity and zero acceleration at lift-off and touchdown, the bump peaks at exactly ``h``
at mid-swing (τ = 1/2), and the foot lands exactly on the target. (placo's ``SwingFoot*``
classes interpret their height argument differently, so this is written out here.)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["SwingTrajectory"]


def _min_jerk(tau: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """s, ds/dτ, d²s/dτ² of the quintic 10τ³ − 15τ⁴ + 6τ⁵."""
    s = tau**3 * (10.0 - 15.0 * tau + 6.0 * tau**2)
    ds = 30.0 * tau**2 * (1.0 - tau) ** 2
    dds = 60.0 * tau * (1.0 - tau) * (1.0 - 2.0 * tau)
    return s, ds, dds


def _bump(tau: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """b, db/dτ, d²b/dτ² of 64 τ³(1 − τ)³ (b(1/2) = 1)."""
    u = tau * (1.0 - tau)
    du = 1.0 - 2.0 * tau
    b = 64.0 * u**3
    db = 192.0 * u**2 * du
    ddb = 192.0 * (2.0 * u * du**2 - 2.0 * u**2)
    return b, db, ddb


@dataclass(frozen=True)
class SwingTrajectory:
    """Sole-frame position of the swing foot between lift-off and touchdown.

    ``start_m``/``end_m`` [m], shape (3,); ``lift_height_m`` apex above the straight line
    between them [m]; ``t_start_s``/``duration_s`` [s]; ``start_yaw_rad``/``end_yaw_rad``
    the sole's yaw at lift-off and touchdown [rad]. Outside the swing the foot rests.
    """

    start_m: np.ndarray
    end_m: np.ndarray
    lift_height_m: float
    t_start_s: float
    duration_s: float
    start_yaw_rad: float = 0.0
    end_yaw_rad: float = 0.0

    def __post_init__(self) -> None:
        for name in ("start_m", "end_m"):
            v = np.array(getattr(self, name), dtype=float).reshape(3)
            v.setflags(write=False)
            object.__setattr__(self, name, v)
        if self.duration_s <= 0.0:
            raise ValueError(f"duration_s must be > 0, got {self.duration_s}")

    def _tau(self, t_s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        t = np.atleast_1d(np.asarray(t_s, dtype=float))
        tau = np.clip((t - self.t_start_s) / self.duration_s, 0.0, 1.0)
        return tau, (t > self.t_start_s) & (t < self.t_start_s + self.duration_s)

    def evaluate_yaw(self, t_s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Yaw [rad], yaw rate [rad/s], yaw acceleration [rad/s²] at ``t_s``, each (n,)."""
        tau, moving = self._tau(t_s)
        s, ds, dds = _min_jerk(tau)
        delta, inv_t = self.end_yaw_rad - self.start_yaw_rad, 1.0 / self.duration_s
        return (self.start_yaw_rad + s * delta, ds * delta * inv_t * moving,
                dds * delta * inv_t**2 * moving)

    def evaluate(self, t_s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Position [m], velocity [m/s], acceleration [m/s²] at ``t_s``, each (n, 3)."""
        t = np.atleast_1d(np.asarray(t_s, dtype=float))
        tau = np.clip((t - self.t_start_s) / self.duration_s, 0.0, 1.0)
        moving = ((t > self.t_start_s) & (t < self.t_start_s + self.duration_s))[:, None]
        s, ds, dds = _min_jerk(tau)
        b, db, ddb = _bump(tau)
        delta = self.end_m - self.start_m
        up = np.array([0.0, 0.0, self.lift_height_m])
        inv_t = 1.0 / self.duration_s
        pos = self.start_m + s[:, None] * delta + b[:, None] * up
        vel = (ds[:, None] * delta + db[:, None] * up) * inv_t * moving
        acc = (dds[:, None] * delta + ddb[:, None] * up) * inv_t**2 * moving
        return pos, vel, acc
