"""Batched walks' per-member work in compiled code: each member's controls written, its
``mj_step`` over the control period, the gather of its readings into the batch's stacked
arrays and its body recorder's tick, in one C call per thread chunk per tick
(docs/performance.md §7).

Why: after the controllers were vectorised, what each walk of a batch still costs in
Python — its controls written, its state gather (five ``np.take``), its body recorder
(copies, contact sums), the stepping loop's per-member calls and its warning check — runs
on the main thread between ticks, serial, beside the stepping threads (Amdahl). Here one
``ctypes`` call per chunk does all of it for the chunk's members with the GIL released, so
each stepping thread does it for its own members, in parallel.

Bit identity: the C code only copies doubles and sums the contacts' normal forces in the
order and grouping of ``numpy.add.reduce`` (its pairwise summation, reproduced in
``rh2_pairwise_sum`` and tested against it); ``mj_step`` is MuJoCo's own, called ``cyc``
times as ``mujoco.mj_step(m, d, cyc)`` does. The trunk's tilt is left to Python: C records
the cosine (the trunk's ``xmat`` z·z), :class:`rh2_sim.walk.bodies.BodyRecorder` applies the
same ``numpy.arccos`` to it as its Python path.

How: compiled once through :func:`rh2_sim.native_build.compiled` with MuJoCo's own
``mjtype.h``, ``mjmodel.h`` and ``mjdata.h`` (shipped in the ``mujoco`` wheel) inlined into
the source, so the cached library's key changes with MuJoCo's structures; ``mj_step`` is
called through :func:`rh2_sim.native_build.mujoco_function`. Where either is unavailable
(no C compiler, no headers, ``RH2_SIM_NATIVE=0``) :func:`library` returns ``None`` and the
batch and the body recorder keep their Python paths (same numbers, slower). As for the
plant's kernel, a MuJoCo *fatal* error inside ``mj_step`` ends the process.
"""

from __future__ import annotations

import ctypes
import functools
import os
import re

import mujoco
import numpy as np

from rh2_sim.native_build import compiled, mujoco_function, native_enabled

__all__ = ["C_SOURCE", "Library", "library", "pairwise_sum"]

C_SOURCE = r"""
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

typedef void (*mj_step_fn)(const mjModel*, mjData*);

/* numpy's pairwise summation of n doubles (numpy/_core/src/umath/loops_utils.h.src,
   PW_BLOCKSIZE 128), as np.add.reduce applies it to a contiguous array. */
double rh2_pairwise_sum(const double* a, int64_t n)
{
    if (n < 8) {
        double res = 0.;
        for (int64_t i = 0; i < n; ++i) res += a[i];
        return res;
    }
    if (n <= 128) {
        double r[8], res;
        int64_t i;
        for (int j = 0; j < 8; ++j) r[j] = a[j];
        for (i = 8; i < n - (n % 8); i += 8) {
            for (int j = 0; j < 8; ++j) r[j] += a[i + j];
        }
        res = ((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7]));
        for (; i < n; ++i) res += a[i];
        return res;
    }
    int64_t n2 = n / 2;
    n2 -= n2 % 8;
    return rh2_pairwise_sum(a, n2) + rh2_pairwise_sum(a + n2, n - n2);
}

/* np.add.reduce of a non-empty or empty double array: the identity 0.0 plus the sum. */
double rh2_add_reduce(const double* a, int64_t n)
{
    double out = 0.0;
    out += rh2_pairwise_sum(a, n);
    return out;
}

/* One walk's body recording (rh2_sim.walk.bodies.BodyRecorder): arrays of n_tick rows. */
typedef struct {
    const mjModel* m;
    const mjData* d;
    int64_t n_tick;
    int64_t trunk;                 /* body id */
    int64_t site_left, site_right; /* sole sites */
    int64_t geom_left, geom_right; /* sole geoms */
    int64_t floor;                 /* floor geom */
    double* pos;       /* (n_tick, nbody - 1, 3) */
    double* quat;      /* (n_tick, nbody - 1, 4) */
    double* soles;     /* (n_tick, 2, 3) */
    double* com;       /* (n_tick, 3): subtree_com[trunk] */
    double* cos_tilt;  /* (n_tick,): the trunk's xmat z.z */
    double* fn;        /* (n_tick, 2): normal forces on the left and right sole */
    int64_t* foreign;  /* (n_tick,): body of the first other geom touching, else kept */
    int64_t* filled;   /* [0]: the last tick recorded here + 1 */
} rh2_bodies;

static int64_t wrap(int64_t i, int64_t n) { return i < 0 ? i + n : i; } /* numpy's a[-1] */

void rh2_bodies_record(const rh2_bodies* b, int64_t k)
{
    if (k < 0 || k >= b->n_tick) return;
    const mjModel* m = b->m;
    const mjData* d = b->d;
    const int64_t nb = m->nbody - 1;
    memcpy(b->pos + k * nb * 3, d->xpos + 3, (size_t)(nb * 3) * sizeof(double));
    memcpy(b->quat + k * nb * 4, d->xquat + 4, (size_t)(nb * 4) * sizeof(double));
    memcpy(b->soles + k * 6, d->site_xpos + 3 * b->site_left, 3 * sizeof(double));
    memcpy(b->soles + k * 6 + 3, d->site_xpos + 3 * b->site_right, 3 * sizeof(double));
    memcpy(b->com + k * 3, d->subtree_com + 3 * b->trunk, 3 * sizeof(double));
    b->cos_tilt[k] = d->xmat[9 * b->trunk + 8];
    const int64_t ncon = d->ncon;
    if (ncon > 0) {
        double small[2][64];
        double* left = small[0];
        double* right = small[1];
        double* heap = NULL;
        if (ncon > 64) {
            heap = (double*)malloc(2 * (size_t)ncon * sizeof(double));
            if (heap) { left = heap; right = heap + ncon; }
        }
        if (ncon <= 64 || heap) {
            int64_t nl = 0, nr = 0, foreign = -1;
            for (int64_t i = 0; i < ncon; ++i) {
                const mjContact* c = d->contact + i;
                int64_t other = (c->geom[0] == b->floor) ? c->geom[1] : c->geom[0];
                if (other == b->geom_left || other == b->geom_right) {
                    /* elliptic cones: the first row of a contact's block is its normal */
                    double normal = d->efc_force[wrap(c->efc_address, d->nefc)];
                    if (other == b->geom_left) left[nl++] = normal;
                    else right[nr++] = normal;
                } else if (foreign < 0) {
                    foreign = m->geom_bodyid[wrap(other, m->ngeom)];
                }
            }
            b->fn[2 * k] = rh2_add_reduce(left, nl);
            b->fn[2 * k + 1] = rh2_add_reduce(right, nr);
            if (foreign >= 0) b->foreign[k] = foreign;
            free(heap);
        }
    }
    b->filled[0] = k + 1;
}

/* One member of a batch (rh2_sim.simulation.batch_stepper.BatchStepper). */
typedef struct {
    const mjModel* m;
    mjData* d;
    int64_t index;              /* the member's row in the batch */
    int64_t nj;                 /* joints */
    const int64_t* ctrl_idx;    /* 3 nj: the 'pos', 'vel' and 'ff' controls per joint */
    const int64_t* qpos_idx;    /* 2 nj: links then rotors */
    const int64_t* qvel_idx;    /* 2 nj */
    const int64_t* act_idx;     /* 2 nj: currents then integrators */
    const int64_t* ten_idx;     /* nj */
    const int64_t* sensor_idx;  /* nj, or NULL: the encoder reads the link qpos */
    double* qpos;               /* the member's rows of the stacked arrays */
    double* qvel;
    double* act;
    double* ten;
    double* enc;
    int64_t* warnings;          /* out: the bad-qacc warnings' count */
    const rh2_bodies* bodies;   /* or NULL */
} rh2_member;

static void gather(const rh2_member* p)
{
    const mjData* d = p->d;
    const int64_t nj = p->nj;
    for (int64_t j = 0; j < 2 * nj; ++j) {
        p->qpos[j] = d->qpos[p->qpos_idx[j]];
        p->qvel[j] = d->qvel[p->qvel_idx[j]];
        p->act[j] = d->act[p->act_idx[j]];
    }
    for (int64_t j = 0; j < nj; ++j) p->ten[j] = d->ten_length[p->ten_idx[j]];
    if (p->sensor_idx) {
        for (int64_t j = 0; j < nj; ++j) p->enc[j] = d->sensordata[p->sensor_idx[j]];
    } else {
        for (int64_t j = 0; j < nj; ++j) p->enc[j] = p->qpos[j];
    }
}

/* For the n members members[index[0..n)]: their controls written from the tick's triplets
   (3, n_member, nj) (if not NULL), cyc physics steps, the gather of the readings, the
   warnings' count and (if attached) the body recording of tick `tick`. */
void rh2_advance(mj_step_fn step, rh2_member* const* members, const int64_t* index,
                 int64_t n, int64_t cyc, int64_t tick, const double* triplets,
                 int64_t n_member)
{
    for (int64_t a = 0; a < n; ++a) {
        const rh2_member* p = members[index[a]];
        if (triplets) {
            const int64_t nj = p->nj;
            for (int64_t c = 0; c < 3; ++c) {
                const double* row = triplets + (c * n_member + p->index) * nj;
                for (int64_t j = 0; j < nj; ++j) p->d->ctrl[p->ctrl_idx[c * nj + j]] = row[j];
            }
        }
        for (int64_t s = 0; s < cyc; ++s) step(p->m, p->d);
        gather(p);
        p->warnings[0] = p->d->warning[mjWARN_BADQACC].number;
        if (p->bodies) rh2_bodies_record(p->bodies, tick);
    }
}
"""

_HEADERS = ("mjtype.h", "mjmodel.h", "mjdata.h")
"""MuJoCo's headers the C code needs, in dependency order (each includes only the ones
before it and the C library's)."""

_P, _L = ctypes.c_void_p, ctypes.c_int64


class BodiesStruct(ctypes.Structure):
    """``rh2_bodies``."""

    _fields_ = [("m", _P), ("d", _P), ("n_tick", _L), ("trunk", _L), ("site_left", _L),
                ("site_right", _L), ("geom_left", _L), ("geom_right", _L), ("floor", _L),
                ("pos", _P), ("quat", _P), ("soles", _P), ("com", _P), ("cos_tilt", _P),
                ("fn", _P), ("foreign", _P), ("filled", _P)]


class MemberStruct(ctypes.Structure):
    """``rh2_member``."""

    _fields_ = [("m", _P), ("d", _P), ("index", _L), ("nj", _L), ("ctrl_idx", _P),
                ("qpos_idx", _P), ("qvel_idx", _P),
                ("act_idx", _P), ("ten_idx", _P), ("sensor_idx", _P), ("qpos", _P),
                ("qvel", _P), ("act", _P), ("ten", _P), ("enc", _P), ("warnings", _P),
                ("bodies", _P)]


def _header_source() -> str | None:
    """MuJoCo's structure headers inlined (their ``#include <mujoco/…>`` lines dropped), or
    ``None`` if the wheel has none."""
    here = os.path.join(os.path.dirname(mujoco.__file__), "include", "mujoco")
    parts = [f"/* MuJoCo {mujoco.__version__} headers */"]
    for name in _HEADERS:
        try:
            with open(os.path.join(here, name), encoding="utf-8") as f:
                text = f.read()
        except OSError:
            return None
        parts.append(re.sub(r"^\s*#\s*include\s*<mujoco/[^>]*>\s*$", "", text,
                            flags=re.MULTILINE))
    return "\n".join(parts)


class Library:
    """The compiled functions and MuJoCo's ``mj_step`` address."""

    def __init__(self, lib: ctypes.CDLL, mj_step: int):
        self.lib, self.mj_step = lib, mj_step
        lib.rh2_pairwise_sum.argtypes = [_P, _L]
        lib.rh2_pairwise_sum.restype = ctypes.c_double
        lib.rh2_add_reduce.argtypes = [_P, _L]
        lib.rh2_add_reduce.restype = ctypes.c_double
        lib.rh2_bodies_record.argtypes = [ctypes.POINTER(BodiesStruct), _L]
        lib.rh2_bodies_record.restype = None
        lib.rh2_advance.argtypes = [_P, _P, _P, _L, _L, _L, _P, _L]
        lib.rh2_advance.restype = None
        self.bodies_record = lib.rh2_bodies_record
        self.advance = lib.rh2_advance

    def add_reduce(self, values: np.ndarray) -> float:
        """``np.add.reduce`` of a 1-d float array, computed by the C code (for tests)."""
        a = np.ascontiguousarray(values, dtype=np.float64)
        return float(self.lib.rh2_add_reduce(a.ctypes.data, a.size))


@functools.cache
def _load() -> Library | None:
    address = mujoco_function("mj_step") if native_enabled() else None
    headers = _header_source() if address is not None else None
    lib = compiled("batch_members", headers + C_SOURCE) if headers is not None else None
    if lib is None or address is None:
        return None
    return Library(lib, address)


def library() -> Library | None:
    """The compiled batch and body-recorder functions, or ``None`` where unavailable (no C
    compiler, no MuJoCo headers or library file, ``RH2_SIM_NATIVE=0``); built once per
    process."""
    return _load()


def pairwise_sum(values: np.ndarray) -> float | None:
    """The C code's ``np.add.reduce`` of ``values`` (``None`` without the library)."""
    lib = library()
    return None if lib is None else lib.add_reduce(values)
