"""The i-PID's tick in compiled code: one C call for every gains group of a
:class:`~rh2_sim.control.grouped.GroupedController` of i-PIDs (``ipid``, ``ipid2``, bare or
:class:`~rh2_sim.control.around_reference.AroundReference`), the walk's controller
(docs/performance.md §1).

Why: the Python tick of the walk's controller is ≈ 60 numpy calls (the measurement hold,
the two FIR filters of F̂, the PID, the saturation, the wrappers' arrays), ≈ 25 µs per tick
on the idle machine, for 12 joints whose arithmetic takes well under a microsecond.

What: :data:`C_SOURCE` computes, element by element, the expressions of
:class:`~rh2_sim.control.ipid.IpidController`, :class:`~rh2_sim.control.limits.PidCore`,
:class:`~rh2_sim.control.limits.MeasurementHold`, :class:`~rh2_sim.estimation.fir.CausalFir`
and the two wrappers in numpy's order and roundings (compiled with
:data:`rh2_sim.native_build.FLAGS`: no fused multiply-add, no reassociation), so commands
and state are bit-identical to the Python path's (tests/control/test_native_ipid.py). The
numpy details it reproduces: a FIR's sum over its taps runs in ring-slot order, starting
from +0.0 when the filter has two or more columns (``add.reduce``) and from the first term
with one (``cumsum``); ``np.clip`` with array bounds is ``min(max(x, lo), hi)`` with NaN
kept, with scalar bounds ``lo > x ? lo : x`` then ``hi < t ? hi : t``.

How: the controller's first tick after a reset runs in Python (it sizes the ring buffers
and the held sample); :func:`bind` then takes over the very state arrays of the Python
objects (the FIR rings in place, the held sample, ∫e, F̂ and the last set-point as owned
copies written in place) and keeps the rings' heads up to date after every call, so the
Python objects always hold the state the Python path would have. Where the kernel is not
available (no C compiler, ``RH2_SIM_NATIVE=0``) or a controller is not an i-PID, the
Python path runs (same numbers, slower).
"""

from __future__ import annotations

import ctypes
import functools
import math
from typing import Any

import numpy as np

from rh2_sim.control.around_reference import AroundReference
from rh2_sim.control.base import DriveCommand, Observation
from rh2_sim.control.ipid import IpidController
from rh2_sim.control.ipid2 import Ipid2Controller
from rh2_sim.native_build import compiled

__all__ = ["C_SOURCE", "NativeIpid", "bind", "kernel_available"]

C_SOURCE = r"""
#include <stdint.h>

/* One CausalFir: n taps, size elements per sample, ring weights (n, n), buffer (n, size),
   its head (newest slot) in a shared int64 array; buf == 0: not used. */
typedef struct {
    int64_t n;
    int64_t size;
    const double* ring;
    double* buf;
    int64_t* head;
} rh2_fir;

/* One gains group: an IpidController (nu 1 or 2), bare or around the reference. */
typedef struct {
    int64_t ncol;
    const int64_t* cols;     /* its columns of the (n_sim, n_joint) arrays */
    int64_t around;          /* 1: AroundReference(inner) */
    int64_t use_acc;         /* 1: the reference derivative is the acceleration (nu = 2) */
    int64_t has_kd;          /* K_D != 0: the error's slope is filtered */
    int64_t rate;            /* 1: the set-point rate FIRs (setpoint_rate = "setpoint") */
    int64_t plain_integral;  /* K_I == 0 or no finite limit: no wind-up test */
    int64_t clamp_integral;  /* K_I > 0 and a finite correction limit */
    int64_t cl_finite;
    int64_t pl_finite;
    double alpha, kp, ki, kd, dt, cl, pl;
    double* last;            /* MeasurementHold._last   (n_sim, ncol) */
    double* v_prev;          /* IpidController._v_prev */
    double* integral;        /* PidCore.integral */
    double* f_hat;           /* IpidController.f_hat */
    rh2_fir fy, fu, diff, rvel, racc;
} rh2_ipid_group;

static int64_t advance(const rh2_fir* f)
{
    if (!f->buf) return 0;
    int64_t h = *f->head + 1;
    if (h == f->n) h = 0;
    *f->head = h;
    return h;
}

/* CausalFir.update for element i: the sum over the taps in slot order; from +0.0 with two
   or more elements (numpy's add.reduce over the first axis), from the first term with one
   (cumsum). */
static double fir_push(const rh2_fir* f, int64_t head, int64_t i, double x)
{
    const int64_t n = f->n, size = f->size;
    double* buf = f->buf;
    const double* w = f->ring + head * n;
    buf[head * size + i] = x;
    double acc;
    int64_t s;
    if (size > 1) {
        acc = 0.0;
        s = 0;
    } else {
        acc = w[0] * buf[i];
        s = 1;
    }
    for (; s < n; ++s) acc = acc + w[s] * buf[s * size + i];
    return acc;
}

/* np.clip with array bounds (numpy's scalar loop: NaN in x kept, max then min) */
static double clip_array(double x, double lo, double hi)
{
    double t = (x != x) ? x : (x > lo ? x : lo);
    return (t != t) ? t : (t < hi ? t : hi);
}

/* np.clip with scalar bounds (numpy's vector loop) */
static double clip_scalar(double x, double lo, double hi)
{
    double t = (lo > x) ? lo : x;
    return (hi < t) ? hi : t;
}

/* saturate(): the correction limit around the reference, then the absolute limit */
static double saturate(const rh2_ipid_group* g, double v, double reference)
{
    if (g->cl_finite) v = clip_array(v, reference - g->cl, reference + g->cl);
    if (g->pl_finite) v = clip_scalar(v, -g->pl, g->pl);
    return v;
}

/* One tick of every group. in: link, ref_measured position, ref_actuated position,
   velocity, acceleration, each (n_sim, n_joint); valid (n_sim, n_joint) bytes;
   out: position, velocity, acceleration of the command, each (n_sim, n_joint). */
void rh2_ipid_step(const rh2_ipid_group* groups, int64_t n_groups, int64_t n_sim,
                   int64_t n_joint, const double* in, const uint8_t* valid, double* out)
{
    const int64_t m = n_sim * n_joint;
    const double* link = in;
    const double* rm = in + m;
    const double* rap = in + 2 * m;
    const double* rav = in + 3 * m;
    const double* raa = in + 4 * m;
    double* op = out;
    double* ov = out + m;
    double* oa = out + 2 * m;
    for (int64_t k = 0; k < n_groups; ++k) {
        const rh2_ipid_group* g = groups + k;
        const int64_t hy = advance(&g->fy), hu = advance(&g->fu), hd = advance(&g->diff);
        const int64_t hv = advance(&g->rvel), ha = advance(&g->racc);
        const int64_t ncol = g->ncol;
        const double alpha = g->alpha, kp = g->kp, ki = g->ki, kd = g->kd;
        for (int64_t r = 0; r < n_sim; ++r) {
            for (int64_t c = 0; c < ncol; ++c) {
                const int64_t i = r * ncol + c, f = r * n_joint + g->cols[c];
                double yin, rmi, rapi, ravi, raai;
                if (g->around) {  /* the inner controller sees ỹ = θ_l − θ_d, reference 0 */
                    yin = link[f] - rm[f];
                    rmi = 0.0; rapi = 0.0; ravi = 0.0; raai = 0.0;
                } else {
                    yin = link[f];
                    rmi = rm[f]; rapi = rap[f]; ravi = rav[f]; raai = raa[f];
                }
                const double y = valid[f] ? yin : g->last[i];
                g->last[i] = y;
                const double up = g->v_prev[i];
                const double sy = fir_push(&g->fy, hy, i, y);
                const double su = fir_push(&g->fu, hu, i, up);
                const double fh = sy - alpha * su;
                g->f_hat[i] = fh;
                const double base = ((g->use_acc ? raai : ravi) - fh) / alpha;
                const double e = rmi - y;
                const double de = g->has_kd ? fir_push(&g->diff, hd, i, e) : 0.0;
                const double fixed = (base + kp * e) + kd * de;
                const double trial = g->integral[i] + e * g->dt;
                double integral;
                if (g->plain_integral) {
                    integral = trial;
                } else {
                    const double v_try = fixed + ki * trial;
                    const double v_sat = saturate(g, v_try, rapi);
                    const double push = ki * e;
                    const int windup = (v_try > v_sat && push > 0) || (v_try < v_sat && push < 0);
                    integral = windup ? g->integral[i] : trial;
                }
                if (g->clamp_integral) {
                    const double bound = g->cl / ki;
                    integral = clip_scalar(integral, -bound, bound);
                }
                g->integral[i] = integral;
                const double v = saturate(g, fixed + ki * integral, rapi);
                g->v_prev[i] = v;
                double vel = ravi, acc = raai;
                if (g->rate) {
                    vel = fir_push(&g->rvel, hv, i, v);
                    acc = fir_push(&g->racc, ha, i, v);
                }
                if (g->around) {
                    op[f] = rap[f] + v;
                    ov[f] = rav[f];
                    oa[f] = raa[f];
                } else {
                    op[f] = v;
                    ov[f] = vel;
                    oa[f] = acc;
                }
            }
        }
    }
}
"""

_P, _L, _D = ctypes.c_void_p, ctypes.c_int64, ctypes.c_double


class _Fir(ctypes.Structure):
    _fields_ = [("n", _L), ("size", _L), ("ring", _P), ("buf", _P), ("head", _P)]


class _Group(ctypes.Structure):
    _fields_ = [("ncol", _L), ("cols", _P), ("around", _L), ("use_acc", _L), ("has_kd", _L),
                ("rate", _L), ("plain_integral", _L), ("clamp_integral", _L),
                ("cl_finite", _L), ("pl_finite", _L),
                ("alpha", _D), ("kp", _D), ("ki", _D), ("kd", _D), ("dt", _D), ("cl", _D),
                ("pl", _D),
                ("last", _P), ("v_prev", _P), ("integral", _P), ("f_hat", _P),
                ("fy", _Fir), ("fu", _Fir), ("diff", _Fir), ("rvel", _Fir), ("racc", _Fir)]


@functools.cache
def _load() -> Any:
    lib = compiled("ipid_step", C_SOURCE)
    if lib is None:
        return None
    fn = lib.rh2_ipid_step
    fn.argtypes = [_P, _L, _L, _L, _P, _P, _P]
    fn.restype = None
    return fn


def kernel_available() -> bool:
    """True when the compiled tick can be used (a C compiler, ``RH2_SIM_NATIVE`` not 0)."""
    return _load() is not None


_SUPPORTED = (IpidController, Ipid2Controller)


def _inner(controller: Any) -> tuple[Any, bool] | None:
    """(the i-PID, around the reference?) of one group's controller, or None."""
    around = type(controller) is AroundReference
    inner = controller.inner if around else controller
    if type(inner) not in _SUPPORTED:
        return None
    return inner, around


def _owned(a: Any, shape: tuple[int, int]) -> np.ndarray:
    """A C-contiguous float64 copy of ``a``, an array of ``shape`` (:func:`bind` checked)."""
    out = np.array(a, dtype=np.float64, order="C", copy=True)
    assert out.shape == shape
    return out


class NativeIpid:
    """The compiled tick bound to one reset :class:`GroupedController` of i-PIDs whose
    Python path has run its first tick (:func:`bind` builds it)."""

    def __init__(self, fn: Any, grouped: Any, shape: tuple[int, int]):
        self._fn = fn
        self.shape = shape
        n_sim, n_joint = shape
        self._in = np.zeros((5, n_sim, n_joint))
        self._valid = np.ones(shape, dtype=np.bool_)
        self._out = np.zeros((3, n_sim, n_joint))
        self._inputs = tuple(self._in[k] for k in range(5))
        self._keep: list[Any] = []  # arrays whose addresses the C structs hold
        self._firs: list[Any] = []  # CausalFir objects, in the order of self._heads
        firs_spec: list[tuple[_Fir, Any]] = []
        groups = (_Group * len(grouped.controllers))()
        for g, (controller, cols) in zip(groups, zip(grouped.controllers, grouped.columns,
                                                      strict=True), strict=True):
            inner, around = _inner(controller)  # type: ignore[misc]  # bind checked it
            self._fill(g, inner, around, cols, (n_sim, int(cols.size)), firs_spec)
        self._heads = np.array([fir._head for fir in self._firs], dtype=np.int64)
        for k, (spec, _fir) in enumerate(firs_spec):
            spec.head = self._heads.ctypes.data + 8 * k
        self._groups = groups
        self._args = (ctypes.addressof(groups), len(groups), n_sim, n_joint,
                      self._in.ctypes.data, self._valid.ctypes.data, self._out.ctypes.data)
        self._into: np.ndarray | None = None  # the last buffer of step_into, its arguments
        self._into_args = self._args

    def _fill(self, g: _Group, ipid: IpidController, around: bool, cols: np.ndarray,
              shape: tuple[int, int], firs_spec: list) -> None:
        pid, est = ipid._pid, ipid._f
        columns = np.ascontiguousarray(cols, dtype=np.int64)
        self._keep.append(columns)
        g.ncol, g.cols, g.around = int(cols.size), columns.ctypes.data, int(around)
        g.use_acc = int(type(ipid) is Ipid2Controller)
        g.has_kd = int(pid.kd != 0.0)
        g.rate = int(ipid._rate is not None)
        cl_finite = math.isfinite(pid.correction_limit_rad)
        pl_finite = math.isfinite(pid.position_limit_rad)
        g.plain_integral = int(pid.ki == 0.0 or not (cl_finite or pl_finite))
        g.clamp_integral = int(pid.ki > 0.0 and cl_finite)
        g.cl_finite, g.pl_finite = int(cl_finite), int(pl_finite)
        g.alpha, g.kp, g.ki, g.kd = est.alpha, pid.kp, pid.ki, pid.kd
        g.dt, g.cl, g.pl = pid._dt_s, pid.correction_limit_rad, pid.position_limit_rad
        # the state the C writes in place: owned copies, set back on the Python objects
        ipid._hold._last = last = _owned(ipid._hold._last, shape)
        ipid._v_prev = v_prev = _owned(ipid._v_prev, shape)
        pid.integral = integral = _owned(pid.integral, shape)
        ipid.f_hat = f_hat = _owned(ipid.f_hat, shape)
        self._keep += [last, v_prev, integral, f_hat]
        g.last, g.v_prev = last.ctypes.data, v_prev.ctypes.data
        g.integral, g.f_hat = integral.ctypes.data, f_hat.ctypes.data
        rate = ipid._rate
        for name, fir in (("fy", est._fir_y), ("fu", est._fir_u),
                          ("diff", pid._diff._fir if g.has_kd else None),
                          ("rvel", rate._vel if g.rate else None),
                          ("racc", rate._acc if g.rate else None)):
            spec = getattr(g, name)
            if fir is None:
                spec.buf = None
                continue
            assert fir._buf is not None  # bind checked every ring is sized
            spec.n, spec.size = fir.length, shape[0] * shape[1]
            spec.ring, spec.buf = fir._ring_w.ctypes.data, fir._buf.ctypes.data
            self._keep += [fir._ring_w, fir._buf]
            self._firs.append(fir)
            firs_spec.append((spec, fir))

    def _take(self, obs: Observation) -> bool:
        """Copy this tick's inputs into the kernel's buffers; False (nothing else changed)
        for inputs it does not take: a measurement of another shape, arrays that do not
        broadcast to the controller's shape."""
        if np.shape(obs.link_position_rad) != self.shape:
            return False
        link, rm, rap, rav, raa = self._inputs
        try:
            link[...] = obs.link_position_rad
            rm[...] = obs.ref_measured.position_rad
            ref = obs.ref_actuated
            rap[...] = ref.position_rad
            rav[...] = ref.velocity_rad_s
            raa[...] = ref.acceleration_rad_s2
            self._valid[...] = obs.valid
        except (ValueError, TypeError):
            return False
        return True

    def _run(self, args: tuple) -> None:
        self._fn(*args)
        for fir, head in zip(self._firs, self._heads.tolist(), strict=True):
            fir._head = head

    def step(self, obs: Observation) -> DriveCommand | None:
        """One tick, or None (nothing changed) for inputs the kernel does not take: the
        caller then runs its Python path, on state that is the Python path's."""
        if not self._take(obs):
            return None
        self._run(self._args)
        out = self._out.copy()
        return DriveCommand(out[0], out[1], out[2])

    def step_into(self, obs: Observation, out: np.ndarray) -> bool:
        """One tick with the command (v, dv/dt, d²v/dt²) written into ``out`` (3, n_sim,
        n_joint), a C-contiguous float64 array (the closed loop's set-point buffer);
        False (nothing changed) where :meth:`step` would return None or ``out`` is not
        such an array."""
        if out is not self._into:
            if (type(out) is not np.ndarray or out.shape != self._out.shape
                    or out.dtype != np.float64 or not out.flags.c_contiguous
                    or not out.flags.writeable):
                return False
            self._into = out
            self._into_args = (*self._args[:-1], out.ctypes.data)
        if not self._take(obs):
            return False
        self._run(self._into_args)
        return True


def bind(grouped: Any) -> NativeIpid | None:
    """The compiled tick for ``grouped`` (a :class:`GroupedController` reset and stepped
    once since), or None: no kernel, a controller that is not an i-PID, or state of
    unexpected shapes (the Python path then keeps running)."""
    fn = _load()
    shape = getattr(grouped, "_shape", None)
    if fn is None or shape is None:
        return None
    for controller, cols in zip(grouped.controllers, grouped.columns, strict=True):
        found = _inner(controller)
        if found is None:
            return None
        ipid, _ = found
        sub = (int(shape[0]), int(cols.size))
        est, pid = ipid._f, ipid._pid
        firs = [est._fir_y, est._fir_u]
        if pid.kd != 0.0:
            firs.append(pid._diff._fir)
        if ipid._rate is not None:
            firs += [ipid._rate._vel, ipid._rate._acc]
        if any(f is None or f._buf is None or f._buf.shape != (f.length, *sub)
               or f._buf.dtype != np.float64 or not f._buf.flags.c_contiguous
               for f in firs):
            return None
        if any(not isinstance(a, np.ndarray) or a.shape != sub
               for a in (ipid._hold._last, ipid._v_prev, pid.integral, ipid.f_hat)):
            return None
    return NativeIpid(fn, grouped, (int(shape[0]), int(shape[1])))
