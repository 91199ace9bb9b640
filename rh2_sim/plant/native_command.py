"""The drivers' command of a tick in compiled code: the joint-side set-points (v, dv/dt,
d²v/dt²) to the motor-side controls (r, ṙ, u_ff) written into MuJoCo's ``ctrl`` and into a
triplet buffer for the bus, in one C call (docs/performance.md §1); the tick's link
reading with the closed loop's runaway test (:class:`LinkReader`), and the joint
recording's plant readings (:class:`StateRecorder`), in one call each.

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

__all__ = ["C_SOURCE", "CommandWriter", "LinkReader", "StateRecorder", "link_reader",
           "state_recorder", "writer"]

C_SOURCE = r"""
#include <math.h>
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

typedef struct {
    int64_t m;
    const double* qpos;
    const double* qvel;
    const int64_t* qpos_i;  /* the links' qpos addresses */
    const int64_t* dof_i;   /* their dof addresses */
    double* link;           /* out: theta_l, m values */
    double link_limit;
    double velocity_limit;
} rh2_links;

/* theta_l into p->link; 1 when every |theta_l| <= link_limit and every |omega_l| <=
   velocity_limit (NaN fails, as max(|x|) <= limit does in numpy), else 0. */
int64_t rh2_read_links(const rh2_links* p)
{
    int64_t ok = 1;
    for (int64_t i = 0; i < p->m; ++i) {
        const double x = p->qpos[p->qpos_i[i]];
        p->link[i] = x;
        if (!(fabs(x) <= p->link_limit)) ok = 0;
    }
    for (int64_t i = 0; i < p->m; ++i) {
        if (!(fabs(p->qvel[p->dof_i[i]]) <= p->velocity_limit)) ok = 0;
    }
    return ok;
}

typedef struct {
    int64_t m;
    const double* qpos;
    const double* qvel;
    const double* act;
    const double* ten_length;
    const int64_t* rotor_qpos_i;
    const int64_t* rotor_dof_i;
    const int64_t* current_i;
    const int64_t* integrator_i;  /* -1: no integrator (0 recorded) */
    const int64_t* tendon_i;
    const double* gear_ratio;
    const double* scale;
    const double* stiffness;
    double* motor;         /* (n_tick, m): theta_m / N */
    double* current;       /* (n_tick, m): act / scale */
    double* spring;        /* (n_tick, m): c * tendon length */
    double* motor_encoder; /* (n_block, m): theta_m (ideal motor encoder) */
    double* motor_velocity;/* (n_block, m) */
    double* integral;      /* (n_block, m) */
} rh2_state_record;

/* Tick k's readings into row k of the per-tick arrays and row slot of the law's block,
   as Plant.motor_position() / gear_ratio, current_a(), spring_torque_nm() (no backlash)
   and driver_law_inputs() (ideal motor encoders). */
void rh2_record_state(const rh2_state_record* p, int64_t k, int64_t slot)
{
    const int64_t m = p->m;
    double* motor = p->motor + k * m;
    double* current = p->current + k * m;
    double* spring = p->spring + k * m;
    double* enc = p->motor_encoder + slot * m;
    double* vel = p->motor_velocity + slot * m;
    double* integral = p->integral + slot * m;
    for (int64_t i = 0; i < m; ++i) {
        const double theta_m = p->qpos[p->rotor_qpos_i[i]];
        motor[i] = theta_m / p->gear_ratio[i];
        current[i] = p->act[p->current_i[i]] / p->scale[i];
        spring[i] = p->stiffness[i] * p->ten_length[p->tendon_i[i]];
        enc[i] = theta_m;
        vel[i] = p->qvel[p->rotor_dof_i[i]];
        integral[i] = p->integrator_i[i] >= 0 ? p->act[p->integrator_i[i]] : 0.0;
    }
}
"""

_P, _L = ctypes.c_void_p, ctypes.c_int64


class _Command(ctypes.Structure):
    _fields_ = [("m", _L), ("parts", _P), ("n", _P), ("ka", _P), ("kv", _P), ("adr", _P),
                ("ctrl", _P), ("triplets", _P)]


class _Links(ctypes.Structure):
    _fields_ = [("m", _L), ("qpos", _P), ("qvel", _P), ("qpos_i", _P), ("dof_i", _P),
                ("link", _P), ("link_limit", ctypes.c_double),
                ("velocity_limit", ctypes.c_double)]


@functools.cache
def _library() -> Any:
    lib = compiled("set_command", C_SOURCE)
    if lib is None:
        return None
    lib.rh2_set_command.argtypes = [_P]
    lib.rh2_set_command.restype = None
    lib.rh2_read_links.argtypes = [_P]
    lib.rh2_read_links.restype = _L
    lib.rh2_record_state.argtypes = [_P, _L, _L]
    lib.rh2_record_state.restype = None
    return lib


def _load() -> Any:
    lib = _library()
    return None if lib is None else lib.rh2_set_command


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


class LinkReader:
    """``read()``: θ_l [rad] of every drive into :attr:`link` (n_sim, n_joint), and 1 when
    every |θ_l| ≤ ``link_limit_rad`` and every |ω_l| ≤ ``velocity_limit_rad_s`` (0 also
    for a NaN), as :meth:`~rh2_sim.plant.Plant.link_position` and ``max |x| <= limit``."""

    def __init__(self, fn: Any, qpos: np.ndarray, qvel: np.ndarray, qpos_i: np.ndarray,
                 dof_i: np.ndarray, shape: tuple[int, int], link_limit_rad: float,
                 velocity_limit_rad_s: float):
        self.link = np.zeros(shape)
        """θ_l of the last read [rad]."""
        self._keep = (qpos, qvel, np.ascontiguousarray(qpos_i, dtype=np.int64),
                      np.ascontiguousarray(dof_i, dtype=np.int64), self.link)
        _, _, qi, di, link = self._keep
        self._struct = _Links(link.size, qpos.ctypes.data, qvel.ctypes.data, qi.ctypes.data,
                              di.ctypes.data, link.ctypes.data, link_limit_rad,
                              velocity_limit_rad_s)
        self.read: Callable[[], int] = functools.partial(fn, ctypes.addressof(self._struct))


def link_reader(qpos: np.ndarray, qvel: np.ndarray, qpos_i: np.ndarray, dof_i: np.ndarray,
                shape: tuple[int, int], link_limit_rad: float,
                velocity_limit_rad_s: float) -> LinkReader | None:
    """A :class:`LinkReader` on MuJoCo's ``qpos``/``qvel`` at the flat addresses ``qpos_i``,
    ``dof_i`` (one per drive), or None where the kernel is unavailable."""
    lib = _library()
    m = int(np.prod(shape))
    if (lib is None or np.size(qpos_i) != m or np.size(dof_i) != m
            or qpos.dtype != np.float64 or qvel.dtype != np.float64
            or not (qpos.flags.c_contiguous and qvel.flags.c_contiguous)
            or (m and (np.min(qpos_i) < 0 or np.max(qpos_i) >= qpos.size
                       or np.min(dof_i) < 0 or np.max(dof_i) >= qvel.size))):
        return None
    return LinkReader(lib.rh2_read_links, qpos, qvel, qpos_i, dof_i, shape, link_limit_rad,
                      velocity_limit_rad_s)


class _StateRecord(ctypes.Structure):
    _fields_ = [(name, _L if name == "m" else _P) for name in (
        "m", "qpos", "qvel", "act", "ten_length", "rotor_qpos_i", "rotor_dof_i", "current_i",
        "integrator_i", "tendon_i", "gear_ratio", "scale", "stiffness", "motor", "current",
        "spring", "motor_encoder", "motor_velocity", "integral")]


def _writable_rows(a: np.ndarray, m: int) -> bool:
    return (type(a) is np.ndarray and a.dtype == np.float64 and a.flags.c_contiguous
            and a.flags.writeable and a.ndim >= 2 and a[0].size == m)


class StateRecorder:
    """``record(k, slot)``: tick ``k``'s θ_m/N, current [A] and spring torque [N·m] into
    row ``k`` of ``motor``, ``current``, ``spring`` (n_tick, n_sim, n_joint), and the
    drivers' law inputs (motor encoder [rad], θ̇_m [rad/s], integral state [rad·s]) into
    row ``slot`` of ``law_inputs`` (three (n_block, n_sim, n_joint) arrays); the numbers of
    :meth:`~rh2_sim.plant.Plant.motor_position` / N, :meth:`~rh2_sim.plant.Plant.current_a`,
    :meth:`~rh2_sim.plant.Plant.spring_torque_nm` and
    :meth:`~rh2_sim.plant.Plant.driver_law_inputs`. No bounds checks: ``k`` < n_tick and
    ``slot`` < n_block are the caller's."""

    def __init__(self, fn: Any, data: Any, plant_arrays: dict[str, np.ndarray],
                 outputs: tuple[np.ndarray, ...]):
        shape = plant_arrays["gear_ratio"].shape
        m = int(np.prod(shape))
        idx = {k: np.ascontiguousarray(np.reshape(v, -1), dtype=np.int64)
               for k, v in plant_arrays.items() if k.endswith("_i")}
        const = {k: _f64(v, shape) for k, v in plant_arrays.items() if not k.endswith("_i")}
        mj = (data.qpos, data.qvel, data.act, data.ten_length)
        self._keep = (mj, idx, const, outputs)
        self._struct = _StateRecord(
            m, *(a.ctypes.data for a in mj),
            *(idx[k].ctypes.data for k in ("rotor_qpos_i", "rotor_dof_i", "current_i",
                                           "integrator_i", "tendon_i")),
            *(const[k].ctypes.data for k in ("gear_ratio", "scale", "stiffness")),
            *(a.ctypes.data for a in outputs))
        self.record: Callable[[int, int], None] = functools.partial(
            fn, ctypes.addressof(self._struct))


def state_recorder(data: Any, plant_arrays: dict[str, np.ndarray],
                   outputs: tuple[np.ndarray, ...]) -> StateRecorder | None:
    """A :class:`StateRecorder` (``outputs``: motor, current, spring, motor encoder, motor
    velocity, integral), or None where the kernel is unavailable or an array is not as it
    needs (C-contiguous float64 rows of n_sim × n_joint, MuJoCo arrays of float64)."""
    lib = _library()
    m = int(np.size(plant_arrays["gear_ratio"]))
    mj = (data.qpos, data.qvel, data.act, data.ten_length)
    if lib is None or len(outputs) != 6 or not all(_writable_rows(a, m) for a in outputs) \
            or not all(a.dtype == np.float64 and a.flags.c_contiguous for a in mj):
        return None
    sizes = {"rotor_qpos_i": mj[0].size, "rotor_dof_i": mj[1].size, "current_i": mj[2].size,
             "integrator_i": mj[2].size, "tendon_i": mj[3].size}
    for key, size in sizes.items():
        a = np.reshape(plant_arrays[key], -1)
        low = -1 if key == "integrator_i" else 0
        if a.size != m or (m and (a.min() < low or a.max() >= size)):
            return None
    if any(np.size(plant_arrays[k]) != m for k in ("scale", "stiffness")):
        return None
    return StateRecorder(lib.rh2_record_state, data, plant_arrays, outputs)
