"""The plant's per-physics-step work in compiled code: the quantised motor encoder, the
links' load torques and the load-dependent friction bound, written before every
``mj_step`` by one C loop that also calls ``mj_step`` (docs/performance.md §1b).

Why: these drive options need the state between physics steps, so the Python loop of
:class:`~rh2_sim.plant.plant.Plant` steps MuJoCo one step at a time with ≈ 20 numpy calls
each (≈ 12 µs per step against ≈ 25–45 µs for ``mj_step``). The C loop computes the same
expressions in the same order in IEEE double precision (compiled with
``-ffp-contract=off``, no fast-math: no fused multiply-add, no reassociation), so its
results are bit-identical to the Python loop's (tests/plant/test_native_steps.py).

How: the C source below is compiled once with the machine's C compiler (``cc``) into a
per-user cache (``$RH2_SIM_CACHE_DIR``, else ``$XDG_CACHE_HOME/rh2-sim``, else
``~/.cache/rh2-sim``), keyed by a hash of the source, the flags and the platform, and
loaded with :mod:`ctypes`. It calls MuJoCo's own ``mj_step`` from the ``libmujoco``
shipped in the ``mujoco`` wheel (the library the bindings already loaded), on the
bindings' ``MjModel``/``MjData`` addresses. Where no compiler or no library is found, or
``RH2_SIM_NATIVE=0`` is set, :func:`kernel` returns ``None`` and the plant keeps its Python
loop (same numbers, slower).

One difference from the Python loop: a MuJoCo *fatal* error inside ``mj_step`` (not a
warning: e.g. its stack arena exhausted) cannot become a Python exception through the C
frame and ends the process.
"""

from __future__ import annotations

import ctypes
import functools

import mujoco
import numpy as np

from rh2_sim.native_build import compiled, mujoco_function, native_enabled

__all__ = ["C_SOURCE", "StepKernel", "kernel"]

C_SOURCE = r"""
#include <math.h>
#include <stdint.h>

typedef void (*mj_step_fn)(const void*, void*);

/* Everything constant over a plant's life: the MuJoCo arrays and the index and
   coefficient arrays of its drives (flat, one entry per drive). */
typedef struct {
    mj_step_fn step;
    const void* model;
    void* data;
    double* qpos;
    double* ctrl;
    double* qfrc;          /* data.qfrc_applied */
    double* frictionloss;  /* model.dof_frictionloss */
    int64_t nq;               /* drives with a quantised motor encoder */
    const int64_t* q_rotor;   /* their rotor qpos address */
    const int64_t* q_ctrl;    /* their 'pos' control address */
    const double* q_step;  /* their encoder step [rad, motor side] */
    const double* command; /* their command in effect: r, r_dot, u_ff rows of nq */
    int64_t nl;               /* links with a load torque (0: none) */
    const int64_t* l_dof;
    int64_t nf;               /* drives with a load-dependent friction (0: none) */
    const int64_t* f_rotor;   /* rotor qpos address */
    const int64_t* f_link;    /* link qpos address */
    const int64_t* f_dof;     /* rotor dof address */
    const double* inv;     /* 1/N */
    const double* stiff;   /* c */
    int64_t backlash;
    const double* low;     /* dead band (-b/2, b/2) of the spring */
    const double* high;
    const double* base;    /* C_t */
    const double* coef;    /* mu / (alpha_m N) */
} rh2_plant;

/* n_steps physics steps with the quantised drives' command p->command in effect over
   them; loads: n_steps rows of nl generalized forces (or NULL). The expressions are the
   Python loop's, operation for operation. */
void rh2_steps(const rh2_plant* p, int64_t n_steps, const double* loads)
{
    const int64_t nq = p->nq;
    const double* triplet = p->command;
    for (int64_t j = 0; j < nq; ++j) {
        p->ctrl[p->q_ctrl[j] + 1] = triplet[nq + j];
        p->ctrl[p->q_ctrl[j] + 2] = triplet[2 * nq + j];
    }
    for (int64_t k = 0; k < n_steps; ++k) {
        double* qpos = p->qpos;
        for (int64_t j = 0; j < nq; ++j) {
            double theta = qpos[p->q_rotor[j]];
            double h = p->q_step[j];
            p->ctrl[p->q_ctrl[j]] = triplet[j] + theta - h * floor(theta / h + 0.5);
        }
        if (loads) {
            const double* row = loads + k * p->nl;
            for (int64_t j = 0; j < p->nl; ++j) p->qfrc[p->l_dof[j]] = row[j];
        }
        for (int64_t j = 0; j < p->nf; ++j) {
            double stretch = qpos[p->f_rotor[j]] * p->inv[j] - qpos[p->f_link[j]];
            if (p->backlash) {
                double lo = p->low[j], hi = p->high[j];
                double c = (stretch != stretch || stretch >= lo) ? stretch : lo;
                c = (c != c || c <= hi) ? c : hi;
                stretch = stretch - c;
            }
            p->frictionloss[p->f_dof[j]] = p->base[j] + p->coef[j] * fabs(p->stiff[j] * stretch);
        }
        p->step(p->model, p->data);
    }
}
"""

_P, _L = ctypes.c_void_p, ctypes.c_int64


class _PlantStruct(ctypes.Structure):
    _fields_ = [("step", _P), ("model", _P), ("data", _P), ("qpos", _P), ("ctrl", _P),
                ("qfrc", _P), ("frictionloss", _P),
                ("nq", _L), ("q_rotor", _P), ("q_ctrl", _P), ("q_step", _P), ("command", _P),
                ("nl", _L), ("l_dof", _P),
                ("nf", _L), ("f_rotor", _P), ("f_link", _P), ("f_dof", _P), ("inv", _P),
                ("stiff", _P), ("backlash", _L), ("low", _P), ("high", _P), ("base", _P),
                ("coef", _P)]


@functools.cache
def _load() -> tuple[ctypes.CDLL, int] | None:
    address = mujoco_function("mj_step") if native_enabled() else None
    lib = compiled("plant_steps", C_SOURCE) if address is not None else None
    if lib is None or address is None:
        return None
    lib.rh2_steps.argtypes = [ctypes.POINTER(_PlantStruct), _L, _P]
    lib.rh2_steps.restype = None
    return lib, address


def _int64(a) -> np.ndarray:
    """A flat C-contiguous int64 copy (the C struct's index arrays are int64_t)."""
    return np.ascontiguousarray(np.reshape(a, -1), dtype=np.int64)


def _f64(a) -> np.ndarray:
    return np.ascontiguousarray(np.reshape(a, -1), dtype=np.float64)


class StepKernel:
    """The C loop bound to one plant's model, data and drives.

    Args:
        model, data: the plant's (their arrays are written in place).
        quantised: the quantised motor encoders as (rotor qpos address, 'pos' control
            address, step [rad]) arrays, or ``None``; their 'vel' and 'ff' controls are the
            next two addresses.
        load_dof: the links' dof addresses that take the load torques (``step(...,
            loads)``).
        friction: the load-dependent friction as (rotor qpos, link qpos, rotor dof, 1/N,
            c, dead band low, high, C_t, μ/(α_m N)) arrays and a backlash flag, or
            ``None``.
    """

    def __init__(self, lib: ctypes.CDLL, mj_step: int, model: mujoco.MjModel,
                 data: mujoco.MjData, quantised: tuple | None, load_dof: np.ndarray,
                 friction: tuple | None):
        self._fn = lib.rh2_steps
        keep = []  # every array the struct points to stays alive with the kernel

        def ptr(a: np.ndarray) -> int:
            keep.append(a)
            return a.ctypes.data

        s = _PlantStruct()
        s.step, s.model, s.data = mj_step, model._address, data._address
        s.qpos, s.ctrl = ptr(data.qpos), ptr(data.ctrl)
        s.qfrc, s.frictionloss = ptr(data.qfrc_applied), ptr(model.dof_frictionloss)
        n_quantised = 0 if quantised is None else _int64(quantised[0]).size
        self.command = np.zeros((3, n_quantised))
        """The quantised drives' command in effect (rows r, ṙ, u_ff, motor side): write it
        in place before :meth:`step`."""
        s.command = ptr(self.command)
        if quantised is not None:
            rotor, ctrl, step = quantised
            s.nq = n_quantised
            s.q_rotor, s.q_ctrl, s.q_step = ptr(_int64(rotor)), ptr(_int64(ctrl)), ptr(_f64(step))
        self.n_load = _int64(load_dof).size
        s.nl, s.l_dof = self.n_load, ptr(_int64(load_dof))
        if friction is not None:
            *arrays, backlash = friction
            rotor, link, dof, inv, stiff, low, high, base, coef = arrays
            s.nf = _int64(rotor).size
            s.f_rotor, s.f_link, s.f_dof = ptr(_int64(rotor)), ptr(_int64(link)), ptr(_int64(dof))
            s.inv, s.stiff = ptr(_f64(inv)), ptr(_f64(stiff))
            s.low, s.high = ptr(_f64(low)), ptr(_f64(high))
            s.base, s.coef = ptr(_f64(base)), ptr(_f64(coef))
            s.backlash = int(bool(backlash))
        self._keep = (keep, model, data)
        self._struct = s
        self._ref = ctypes.byref(s)

    def step(self, n_steps: int, loads: np.ndarray | None = None) -> None:
        """``n_steps`` physics steps with :attr:`command` in effect (``loads``: (n_steps,
        n_load) generalized forces on the load dofs at each step, if given)."""
        if loads is None:
            self._fn(self._ref, n_steps, None)
            return
        rows = np.ascontiguousarray(loads, dtype=np.float64)
        if rows.shape != (n_steps, self.n_load):
            raise ValueError(f"loads of shape {rows.shape}, expected {(n_steps, self.n_load)}")
        self._fn(self._ref, n_steps, rows.ctypes.data)


def kernel() -> tuple[ctypes.CDLL, int] | None:
    """The compiled loop and MuJoCo's ``mj_step`` address, or ``None`` where unavailable
    (no C compiler, no ``libmujoco`` file, ``RH2_SIM_NATIVE=0``); built once per process."""
    return _load()
