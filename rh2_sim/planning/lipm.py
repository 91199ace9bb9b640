"""Cart-table (LIPM) model with piecewise-constant CoM jerk, in closed form.

Per horizontal axis the CoM ``c`` has piecewise-constant jerk ``u_j`` on
``[t_0 + j·dt, t_0 + (j+1)·dt)``. At any time the CoM position, velocity and acceleration
are affine in the jerks, so ZMP constraints ``p = c − (h/g) c̈`` can be imposed at any
instant, not only at the knots. Before ``t_0`` the CoM rests at its initial position; the
planner forces rest at the end of the window too.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["JerkBasis", "STANDARD_GRAVITY_M_PER_S2"]

STANDARD_GRAVITY_M_PER_S2 = 9.80665


@dataclass(frozen=True)
class JerkBasis:
    """Maps jerks (n_knot,) to CoM position/velocity/acceleration at given times."""

    t0_s: float
    dt_s: float
    n_knot: int

    @property
    def t_end_s(self) -> float:
        return self.t0_s + self.n_knot * self.dt_s

    def matrices(self, t_s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(P, V, A)`` of shape (n_t, n_knot): c = c_0 + P u, ċ = V u, c̈ = A u."""
        t = np.clip(np.atleast_1d(np.asarray(t_s, dtype=float)), self.t0_s, self.t_end_s)
        starts = self.t0_s + self.dt_s * np.arange(self.n_knot)
        d0 = np.maximum(t[:, None] - starts[None, :], 0.0)
        d1 = np.maximum(d0 - self.dt_s, 0.0)
        return (d0**3 - d1**3) / 6.0, (d0**2 - d1**2) / 2.0, d0 - d1

    def evaluate(self, jerk: np.ndarray, t_s: np.ndarray
                 ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(P u, V u, A u)`` of :meth:`matrices` for jerks ``jerk`` (n_knot, k) [m/s³],
        each (n_t, k) [m, m/s, m/s²], without forming the matrices: the state at each knot
        by exact integration of the constant jerks, then the cubic from the knot before."""
        u = np.asarray(jerk, dtype=float)
        dt = self.dt_s
        states = np.zeros((self.n_knot + 1, 3) + u.shape[1:])
        for j in range(self.n_knot):
            c, v, a = states[j]
            states[j + 1] = (c + v * dt + a * dt**2 / 2 + u[j] * dt**3 / 6,
                             v + a * dt + u[j] * dt**2 / 2, a + u[j] * dt)
        t = np.clip(np.atleast_1d(np.asarray(t_s, dtype=float)), self.t0_s, self.t_end_s)
        k = np.clip(np.floor((t - self.t0_s) / dt).astype(int), 0, max(self.n_knot - 1, 0))
        tau = (t - self.t0_s - k * dt).reshape((-1,) + (1,) * (u.ndim - 1))
        c, v, a = states[k, 0], states[k, 1], states[k, 2]
        uj = u[k] if self.n_knot else np.zeros_like(c)
        return (c + v * tau + a * tau**2 / 2 + uj * tau**3 / 6,
                v + a * tau + uj * tau**2 / 2, a + uj * tau)
