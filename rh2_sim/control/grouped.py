"""Several controllers side by side, each on its own columns of the (n_sim, n_joint) arrays.

The controllers take scalar gains; per-joint gains are one controller object per joint (or
per group of joints sharing gains), and :class:`GroupedController` routes the columns.
When every group is an i-PID (the walk's controller) and the compiled tick is available,
every tick after the first runs in one C call (:mod:`rh2_sim.control.native_ipid`; the same
commands and state bit for bit).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from rh2_sim.control import native_ipid
from rh2_sim.control.base import DriveCommand, JointController, Observation, Reference
from rh2_sim.errors import ConfigError

__all__ = ["GroupedController"]


def _cols(ref: Reference, idx: np.ndarray) -> Reference:
    return Reference(*(np.broadcast_to(a, a.shape)[..., idx] if np.ndim(a) else a
                       for a in (ref.position_rad, ref.velocity_rad_s, ref.acceleration_rad_s2)))


class GroupedController:
    """``controllers[g]`` drives the columns ``columns[g]``; every column exactly once."""

    def __init__(self, name: str, controllers: Sequence[JointController],
                 columns: Sequence[Sequence[int]]):
        if len(controllers) != len(columns):
            raise ConfigError("one column list per controller")
        flat = sorted(c for cols in columns for c in cols)
        if flat != list(range(len(flat))):
            raise ConfigError(f"columns must cover 0..n-1 exactly once, got {flat}")
        self.name = name
        self.controllers = tuple(controllers)
        self.columns = tuple(np.asarray(c, dtype=int) for c in columns)
        self.n_joint = len(flat)
        self._native: native_ipid.NativeIpid | None = None  # bound after reset's first tick
        self._bind_native = False

    def reset(self, shape: tuple[int, int], dt_s: float) -> None:
        if shape[1] != self.n_joint:
            raise ConfigError(f"{self.n_joint} columns configured, plant has {shape[1]}")
        self._shape = tuple(shape)
        for c, idx in zip(self.controllers, self.columns, strict=True):
            c.reset((shape[0], idx.size), dt_s)
        self._native = None
        self._bind_native = True  # after the first (Python) tick, which sizes the state

    def step(self, obs: Observation) -> DriveCommand:
        native = self._native
        if native is not None:
            cmd = native.step(obs)
            if cmd is not None:
                return cmd
            self._native = None  # inputs the kernel does not take: Python from here on
        cmd = self._step_python(obs)
        if self._bind_native:
            self._bind_native = False
            self._native = native_ipid.bind(self)
        return cmd

    def step_into(self, obs: Observation, out: np.ndarray) -> bool:
        """:meth:`step` with the command (v, dv/dt, d²v/dt²) written into ``out``
        (3, n_sim, n_joint) by the compiled tick; False, with nothing done, where that tick
        is not running (the first tick, no kernel, not i-PIDs): call :meth:`step` then."""
        native = self._native
        return native is not None and native.step_into(obs, out)

    def _step_python(self, obs: Observation) -> DriveCommand:
        if len(self.controllers) == 1:  # one gain set: no column routing needed
            return self.controllers[0].step(obs)
        out = [np.empty(self._shape) for _ in range(3)]
        for c, idx in zip(self.controllers, self.columns, strict=True):
            sub = Observation(obs.time_s, obs.link_position_rad[:, idx], obs.valid[:, idx],
                              _cols(obs.ref_measured, idx), _cols(obs.ref_actuated, idx))
            cmd = c.step(sub)
            for o, a in zip(out, (cmd.position_rad, cmd.velocity_rad_s,
                                  cmd.acceleration_rad_s2), strict=True):
                o[:, idx] = a
        return DriveCommand(*out)
