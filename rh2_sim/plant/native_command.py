"""The drivers' command of a tick in compiled code: the joint-side set-points (v, dv/dt,
d²v/dt²) to the motor-side controls (r, ṙ, u_ff) written into MuJoCo's ``ctrl`` and into a
triplet buffer for the bus, in one C call (docs/performance.md §1).

The expressions are :meth:`~rh2_sim.plant.driver_law.DriverLaw.controls`' in numpy's order
(``r = N v``, ``ṙ = N dv/dt``, ``u_ff = (k_a N) d²v/dt² + k_v ṙ``), compiled with
:data:`rh2_sim.native_build.FLAGS` (no fused multiply-add), so the controls are
bit-identical to :meth:`~rh2_sim.plant.Plant.set_command`'s (tests/plant/test_native_command.py).
Where no kernel is available (no C compiler, ``RH2_SIM_NATIVE=0``) :func:`writer` returns
``None`` and the caller keeps :meth:`~rh2_sim.plant.Plant.set_command`.
"""

from __future__ import annotations

import ctypes
import functools
from collections.abc import Callable
from typing import Any

import numpy as np

from rh2_sim.native_build import compiled

__all__ = ["C_SOURCE", "CommandWriter", "writer"]

C_SOURCE = r"""
#include <stdint.h>

typedef struct {
    int64_t m;              /* drives: n_sim * n_joint */
    const double* parts;    /* v, dv/dt, d2v/dt2: 3 rows of m */
    const double* n;        /* gear ratio N */
    const double* ka;       /* ff_accel_gain */
    const double* kv;       /* ff_velocity_gain */
    const int64_t* adr;     /* ctrl addresses of r, r_dot, u_ff: 3 rows of m */
    double* ctrl;           /* MjData.ctrl */
    double* triplets;       /* the controls written: 3 rows of m */
} rh2_command;

void rh2_set_command(const rh2_command* c)
{
    const int64_t m = c->m;
    for (int64_t i = 0; i < m; ++i) {
        const double n = c->n[i];
        const double r = n * c->parts[i];
        const double vel = n * c->parts[m + i];
        const double u_ff = (c->ka[i] * n) * c->parts[2 * m + i] + c->kv[i] * vel;
        c->ctrl[c->adr[i]] = r;
        c->ctrl[c->adr[m + i]] = vel;
        c->ctrl[c->adr[2 * m + i]] = u_ff;
        c->triplets[i] = r;
        c->triplets[m + i] = vel;
        c->triplets[2 * m + i] = u_ff;
    }
}
"""

_P, _L = ctypes.c_void_p, ctypes.c_int64


class _Command(ctypes.Structure):
    _fields_ = [("m", _L), ("parts", _P), ("n", _P), ("ka", _P), ("kv", _P), ("adr", _P),
                ("ctrl", _P), ("triplets", _P)]


@functools.cache
def _load() -> Any:
    lib = compiled("set_command", C_SOURCE)
    if lib is None:
        return None
    fn = lib.rh2_set_command
    fn.argtypes = [_P]
    fn.restype = None
    return fn


def _f64(a: np.ndarray, shape: tuple[int, ...]) -> np.ndarray:
    return np.ascontiguousarray(np.broadcast_to(a, shape), dtype=np.float64)


class CommandWriter:
    """``write()``: the controls of ``parts`` (3, n_sim, n_joint) [rad, rad/s, rad/s²] into
    ``ctrl`` and into :attr:`triplets` (3, n_sim, n_joint), motor side."""

    def __init__(self, fn: Any, parts: np.ndarray, law: Any, triplet_adr: np.ndarray,
                 ctrl: np.ndarray):
        shape = parts.shape[1:]
        self.triplets = np.zeros(parts.shape)
        """The controls last written (r, ṙ, u_ff), shape (3, n_sim, n_joint)."""
        self._keep = (parts, ctrl, _f64(law.gear_ratio, shape), _f64(law.ff_accel_gain, shape),
                      _f64(law.ff_velocity_gain, shape),
                      np.ascontiguousarray(triplet_adr, dtype=np.int64), self.triplets)
        _, _, n, ka, kv, adr, trip = self._keep
        self._struct = _Command(int(np.prod(shape)), parts.ctypes.data, n.ctypes.data,
                                ka.ctypes.data, kv.ctypes.data, adr.ctypes.data,
                                ctrl.ctypes.data, trip.ctypes.data)
        self.write: Callable[[], None] = functools.partial(fn, ctypes.addressof(self._struct))


def writer(parts: np.ndarray, law: Any, triplet_adr: np.ndarray,
           ctrl: np.ndarray) -> CommandWriter | None:
    """A :class:`CommandWriter` reading ``parts`` (C-contiguous float64, (3, n_sim, n_joint)),
    or None where the kernel is unavailable or the arrays are not as it needs them."""
    fn = _load()
    if (fn is None or type(parts) is not np.ndarray or parts.dtype != np.float64
            or not parts.flags.c_contiguous or parts.ndim != 3 or parts.shape[0] != 3
            or np.shape(triplet_adr) != parts.shape or ctrl.dtype != np.float64
            or not ctrl.flags.c_contiguous):
        return None
    adr = np.asarray(triplet_adr)
    if adr.size and (adr.min() < 0 or adr.max() >= ctrl.size):
        return None
    return CommandWriter(fn, parts, law, adr, ctrl)
