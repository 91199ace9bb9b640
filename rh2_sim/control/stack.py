"""Several controllers side by side on the rows of one ``(n_sim, n_joint)`` array.

Lets one MuJoCo model with n_sim joints run a different controller (or gain set) on each
group of rows: the benchmark's six controllers, or the perturbed gain sets of a
finite-difference gradient, in one simulation.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from rh2_sim.control.base import DriveCommand, JointController, Observation, Reference
from rh2_sim.errors import ConfigError

__all__ = ["StackedController"]


def _rows(x, sl: slice, n_rows: int):
    a = np.asarray(x)
    return a[sl] if a.ndim >= 1 and a.shape[0] == n_rows else a


def _ref_rows(ref: Reference, sl: slice, n: int) -> Reference:
    return Reference(_rows(ref.position_rad, sl, n), _rows(ref.velocity_rad_s, sl, n),
                     _rows(ref.acceleration_rad_s2, sl, n))


class StackedController:
    """Controller ``k`` drives rows ``[start_k, start_k + rows[k])`` of the arrays.

    Args:
        controllers: the sub-controllers, in row order.
        rows: how many rows each one drives (default: one each).
    """

    name = "stack"

    def __init__(self, controllers: Sequence[JointController],
                 rows: Sequence[int] | None = None):
        self.controllers = tuple(controllers)
        counts = [1] * len(self.controllers) if rows is None else [int(r) for r in rows]
        if len(counts) != len(self.controllers) or min(counts, default=0) < 1:
            raise ConfigError(f"rows {counts!r} must give a count >= 1 for each of the "
                              f"{len(self.controllers)} controllers")
        edges = np.concatenate([[0], np.cumsum(counts)])
        self.slices = tuple(slice(int(a), int(b)) for a, b in zip(edges[:-1], edges[1:],
                                                                  strict=True))
        self.n_rows = int(edges[-1])

    def reset(self, shape: tuple[int, int], dt_s: float) -> None:
        """Reset every sub-controller for its block of rows."""
        if shape[0] != self.n_rows:
            raise ConfigError(f"stacked controllers drive {self.n_rows} rows, not {shape[0]}")
        for c, sl in zip(self.controllers, self.slices, strict=True):
            c.reset((sl.stop - sl.start, shape[1]), dt_s)

    def step(self, obs: Observation) -> DriveCommand:
        """Step each sub-controller on its rows and stack their commands."""
        n = self.n_rows
        out = np.empty((3, *np.shape(obs.link_position_rad)))
        for c, sl in zip(self.controllers, self.slices, strict=True):
            sub = Observation(obs.time_s, _rows(obs.link_position_rad, sl, n),
                              _rows(obs.valid, sl, n), _ref_rows(obs.ref_measured, sl, n),
                              _ref_rows(obs.ref_actuated, sl, n))
            cmd = c.step(sub)
            out[0, sl] = cmd.position_rad  # assignment broadcasts
            out[1, sl] = cmd.velocity_rad_s
            out[2, sl] = cmd.acceleration_rad_s2
        return DriveCommand(out[0], out[1], out[2])
