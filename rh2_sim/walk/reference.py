"""Plan samples → a C² reference callable at any instant (quintic Hermite per interval)."""

from __future__ import annotations

import math

import numpy as np

from rh2_sim.control.base import Reference
from rh2_sim.errors import ConfigError
from rh2_sim.walk.native_reference import NativeInstant

__all__ = ["PlanReference"]


class PlanReference:
    """θ_d, θ̇_d, θ̈_d between plan samples by quintic Hermite interpolation.

    On each interval [t_k, t_k + h] the quintic matching position, velocity and
    acceleration at both ends is used, so the reference is C² and exact at the samples.
    Before the first and after the last sample the end values are held (the plan starts and
    ends at rest; velocity and acceleration are then zero).

    Args:
        time_s: sample times of the plan [s], shape (n_t,), uniformly spaced.
        q_rad, qd_rad_per_s, qdd_rad_per_s2: samples, shape (n_t, n_joint).
        time_offset_s: simulation time of the plan's t = 0 [s] (extra standing before it).
    """

    def __init__(self, time_s: np.ndarray, q_rad: np.ndarray, qd_rad_per_s: np.ndarray,
                 qdd_rad_per_s2: np.ndarray, time_offset_s: float = 0.0):
        t = np.asarray(time_s, dtype=float)
        if t.ndim != 1 or t.size < 2:
            raise ConfigError("PlanReference needs at least two samples")
        steps = np.diff(t)
        if np.ptp(steps) > 1e-9 * steps.mean():
            raise ConfigError("PlanReference needs uniformly spaced samples")
        self.t0_s = float(t[0]) + time_offset_s
        self.h_s = float(steps.mean())
        self.n_t = t.size
        self.q = np.asarray(q_rad, dtype=float)
        self.qd = np.asarray(qd_rad_per_s, dtype=float)
        self.qdd = np.asarray(qdd_rad_per_s2, dtype=float)
        self.n_joint = self.q.shape[1]
        self.end_s = self.t0_s + (self.n_t - 1) * self.h_s
        h = self.h_s
        p0, p1 = self.q[:-1], self.q[1:]
        v0, v1 = self.qd[:-1] * h, self.qd[1:] * h
        a0, a1 = self.qdd[:-1] * h * h, self.qdd[1:] * h * h
        dp = p1 - p0
        # quintic p(s) = Σ c_i s^i, s ∈ [0, 1], matching p, dp/ds, d²p/ds² at both ends
        coef = np.stack([p0, v0, 0.5 * a0,
                         10 * dp - 6 * v0 - 4 * v1 - 1.5 * a0 + 0.5 * a1,
                         -15 * dp + 8 * v0 + 7 * v1 + 1.5 * a0 - a1,
                         6 * dp - 3 * v0 - 3 * v1 - 0.5 * a0 + 0.5 * a1], axis=-1)
        self._coef = coef  # (n_t - 1, n_joint, 6)
        d1 = coef[..., 1:] * np.arange(1, 6) / h
        d2 = d1[..., 1:] * np.arange(1, 5) / h
        # one (n_t - 1, n_joint, 3, 6) table: rows position, velocity, acceleration
        table = np.zeros(coef.shape[:2] + (3, 6))
        table[..., 0, :], table[..., 1, :5], table[..., 2, :4] = coef, d1, d2
        self._table = table
        self._scale = np.array([1.0, 1.0 / h, 1.0 / (h * h)])
        self._exponents = np.arange(6)
        self._shapes: dict[tuple[int, ...], tuple[int, ...]] = {}
        self._native = NativeInstant.build(table, self._exponents)
        """One instant's rows in compiled code (:mod:`rh2_sim.walk.native_reference`; the
        same numbers), or None: numpy."""

    def _at_instant(self, t_s: float, shape: tuple[int, ...]) -> Reference:
        """The reference at one instant ``t_s`` [s] for every joint, shaped ``shape``."""
        x = (t_s - self.t0_s) / self.h_s
        k0 = min(max(math.floor(x), 0), self.n_t - 2)
        s0 = min(max(x - k0, 0.0), 1.0)
        native = self._native
        if native is not None and shape[0] == 1:
            rows = native.rows(k0, s0, x < 0.0 or x > self.n_t - 1)
            return Reference(rows[0], rows[1], rows[2])
        out = self._table[k0] @ (s0 ** self._exponents)  # (n_joint, 3)
        if x < 0.0 or x > self.n_t - 1:
            out[:, 1:] = 0.0
        rows = out.T.reshape(3, *shape) if shape[0] == 1 else \
            np.broadcast_to(out.T[:, None, :], (3, *shape))
        return Reference(rows[0], rows[1], rows[2])

    def _at(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        x = (t - self.t0_s) / self.h_s
        k = np.clip(np.floor(x).astype(int), 0, self.n_t - 2)
        s = np.clip(x - k, 0.0, 1.0)
        held = (x < 0.0) | (x > self.n_t - 1)
        return k, s, held

    scalar_instant = True
    """A float ``t_s`` is one instant for every joint: the result is shaped (1, n_joint),
    the same numbers as for an array of that shape holding the instant (the closed loop
    passes floats when every drive has the same bus delays,
    :class:`~rh2_sim.simulation.stepper.ClosedLoopStepper`)."""

    def __call__(self, t_s: np.ndarray | float) -> Reference:
        """Reference at ``t_s`` [s]: element (i, j) of the result is joint j at
        ``t_s[i, j]``; ``t_s`` broadcasts to (n_sim, n_joint)."""
        if type(t_s) is float:
            return self._at_instant(t_s, (1, self.n_joint))
        t = np.asarray(t_s, dtype=float)
        shape = self._shapes.get(t.shape)
        if shape is None:
            shape = self._shapes[t.shape] = np.broadcast_shapes(t.shape, (1, self.n_joint))
        first = float(t.flat[0]) if t.size else 0.0
        if t.size and (t.size == 1 or (t == first).all()):  # one instant for every joint
            return self._at_instant(first, shape)
        t = np.broadcast_to(t, shape)
        k, s, held = self._at(t)
        c = self._coef[k, np.broadcast_to(np.arange(self.n_joint), shape)]
        pos = c[..., 0] + s * (c[..., 1] + s * (c[..., 2] + s * (c[..., 3] + s * (
            c[..., 4] + s * c[..., 5]))))
        vel = c[..., 1] + s * (2 * c[..., 2] + s * (3 * c[..., 3] + s * (
            4 * c[..., 4] + s * 5 * c[..., 5])))
        acc = 2 * c[..., 2] + s * (6 * c[..., 3] + s * (12 * c[..., 4] + s * 20 * c[..., 5]))
        vel = np.where(held, 0.0, vel * self._scale[1])
        acc = np.where(held, 0.0, acc * self._scale[2])
        return Reference(*(np.broadcast_to(a, shape) for a in (pos, vel, acc)))
