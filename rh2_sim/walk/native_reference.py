"""The plan reference at one instant in compiled code: the quintic table's product with
(1, s, …, s⁵) for every joint and the transposition into (θ_d, θ̇_d, θ̈_d) rows, in one C
call (docs/performance.md §1).

numpy evaluates ``table[k] @ s_powers`` ((n_joint, 3, 6) @ (6,)) as one BLAS ``dgemv`` per
joint, whose summation order is the BLAS kernel's (it depends on the CPU; no C expression
reproduces it everywhere). The kernel therefore calls that very function, the
``cblas_dgemv`` of the BLAS library numpy is linked with, with the arguments numpy passes
(column-major, transposed, 6 × 3, lda 6), so the products are numpy's by construction; the
powers of s stay numpy's (``s ** arange(6)``: its SIMD ``pow`` is not libm's). Because the
library is found by name, :meth:`NativeInstant.agrees` compares the kernel with the numpy
expression on a set of instants before it is used (:class:`~rh2_sim.walk.reference.
PlanReference` keeps numpy where it does not agree, where no BLAS symbol or no C compiler is
found, or with ``RH2_SIM_NATIVE=0``).
"""

from __future__ import annotations

import ctypes
import functools
import glob
import os
from typing import Any

import numpy as np

from rh2_sim.native_build import compiled

__all__ = ["C_SOURCE", "NativeInstant", "dgemv_address"]

C_SOURCE = r"""
#include <stdint.h>

typedef void (*dgemv_fn)(int order, int trans, int64_t m, int64_t n, double alpha,
                         const double* a, int64_t lda, const double* x, int64_t incx,
                         double beta, double* y, int64_t incy);

typedef struct {
    dgemv_fn gemv;       /* the cblas_dgemv numpy's matmul calls (64-bit integers) */
    const double* table; /* (n_interval, n_joint, 3, 6) */
    int64_t n_joint;
    const double* pw;    /* s^0 .. s^5 */
    double* y;           /* (n_joint, 3): table[k] @ pw */
    double* out;         /* (3, n_joint): position, velocity, acceleration */
} rh2_instant;

/* numpy's table[k] @ pw: per joint cblas_dgemv(ColMajor, Trans, 6, 3, 1, A, 6, pw, 1, 0, y,
   1); then the rows, velocity and acceleration zero where the plan is held. */
void rh2_instant_eval(const rh2_instant* r, int64_t k, int64_t held)
{
    const int64_t nj = r->n_joint;
    const double* a = r->table + k * nj * 18;
    for (int64_t j = 0; j < nj; ++j)
        r->gemv(102, 112, 6, 3, 1.0, a + 18 * j, 6, r->pw, 1, 0.0, r->y + 3 * j, 1);
    for (int64_t j = 0; j < nj; ++j) {
        r->out[j] = r->y[3 * j];
        r->out[nj + j] = held ? 0.0 : r->y[3 * j + 1];
        r->out[2 * nj + j] = held ? 0.0 : r->y[3 * j + 2];
    }
}
"""

_P, _L = ctypes.c_void_p, ctypes.c_int64
_SYMBOLS = ("scipy_cblas_dgemv64_", "cblas_dgemv64_", "scipy_cblas_dgemv", "cblas_dgemv")
"""Names of numpy's ``cblas_dgemv`` (the bundled scipy-openblas, 64-bit integers, first)."""


class _Instant(ctypes.Structure):
    _fields_ = [("gemv", _P), ("table", _P), ("n_joint", _L), ("pw", _P), ("y", _P),
                ("out", _P)]


@functools.cache
def dgemv_address() -> int | None:
    """The address of the ``cblas_dgemv`` of the BLAS bundled with numpy, or None."""
    here = os.path.dirname(os.path.dirname(np.__file__))
    libs = sorted(glob.glob(os.path.join(here, "numpy.libs", "*openblas*"))
                  + glob.glob(os.path.join(os.path.dirname(np.__file__), ".dylibs",
                                           "*openblas*")))
    for path in libs:
        try:
            lib = ctypes.CDLL(path)
        except OSError:
            continue
        for name in _SYMBOLS:
            if hasattr(lib, name):
                return ctypes.cast(getattr(lib, name), ctypes.c_void_p).value
    return None


@functools.cache
def _load() -> Any:
    address = dgemv_address()
    lib = compiled("plan_instant", C_SOURCE) if address is not None else None
    if lib is None:
        return None
    fn = lib.rh2_instant_eval
    fn.argtypes = [_P, _L, _L]
    fn.restype = None
    return fn, address


class NativeInstant:
    """The kernel bound to one table (n_interval, n_joint, 3, 6) and its exponents
    ``arange(6)``: :meth:`rows` gives the (3, 1, n_joint) rows at interval ``k``, fraction
    ``s``."""

    def __init__(self, fn: Any, address: int, table: np.ndarray, exponents: np.ndarray):
        self._table = np.ascontiguousarray(table, dtype=np.float64)
        self._exponents = exponents
        n_joint = self._table.shape[1]
        self.pw = np.zeros(6)
        """s⁰ … s⁵ of the last call."""
        self._y = np.zeros((n_joint, 3))
        self._out = np.zeros((3, 1, n_joint))
        self._struct = _Instant(address, self._table.ctypes.data, n_joint, self.pw.ctypes.data,
                                self._y.ctypes.data, self._out.ctypes.data)
        self._call = functools.partial(fn, ctypes.addressof(self._struct))

    def rows(self, k: int, s: float, held: bool) -> np.ndarray:
        """(θ_d, θ̇_d, θ̈_d) rows at interval ``k``, fraction ``s`` ∈ [0, 1], shape
        (3, 1, n_joint), a fresh array; velocity and acceleration 0 where ``held``."""
        np.power(s, self._exponents, out=self.pw)  # numpy's s ** exponents
        self._call(k, held)
        return self._out.copy()

    @classmethod
    def build(cls, table: np.ndarray, exponents: np.ndarray) -> NativeInstant | None:
        """The kernel for ``table``, or None where unavailable or where it does not agree
        with numpy (:meth:`agrees`)."""
        found = _load()
        if (found is None or table.ndim != 4 or table.shape[2:] != (3, 6)
                or not np.array_equal(exponents, np.arange(6))):
            return None
        kernel = cls(found[0], found[1], table, exponents)
        return kernel if kernel.agrees(table) else None

    def agrees(self, table: np.ndarray, n: int = 64) -> bool:
        """True when :meth:`rows` equals numpy's ``(table[k] @ s ** exponents).T`` bit for
        bit at ``n`` intervals and fractions s (the ends included)."""
        rng = np.random.default_rng(0)
        ks = rng.integers(0, table.shape[0], n)
        ss = np.concatenate([[0.0, 1.0], rng.random(n - 2)])
        for k, s in zip(ks.tolist(), ss.tolist(), strict=True):
            expected = (table[k] @ (s ** self._exponents)).T
            got = self.rows(k, s, False)[:, 0, :]
            if not np.array_equal(got.view(np.uint64),
                                  np.ascontiguousarray(expected).view(np.uint64)):
                return False
        return True
