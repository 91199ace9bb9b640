"""A convex quadratic program with sparse matrices, solved exactly.

``min ½ zᵀ P z + qᵀ z  subject to  A z = b,  G z ≤ h`` with ``P`` positive semi-definite
(positive definite on the null space of ``A``). A primal-dual interior-point method
(Mehrotra's predictor-corrector) finds the optimum and its active set; the solution is then
*polished*: the equality-constrained problem with the active inequalities held as
equalities is solved directly, and kept only if it is primal feasible (every ``G z ≤ h``
within :data:`FEASIBILITY_TOL`) and dual feasible (no negative multiplier) — then it is
the exact optimum (to rounding), as an active-set solver would return it. Each Newton step
is one sparse LU factorisation (SciPy's SuperLU) of the KKT matrix, whose size grows
linearly with the horizon of a banded (time-ordered) problem.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import splu

__all__ = ["solve_sparse_qp", "QPInfeasibleError", "FEASIBILITY_TOL"]

FEASIBILITY_TOL = 1e-12
"""Largest constraint violation of an accepted solution, in the constraints' units."""
_MAX_ITERATIONS = 80
_TOL = 1e-11
_DIVERGED = 1e12


class QPInfeasibleError(RuntimeError):
    """The interior-point iterations did not converge (the constraints admit no point)."""


def _kkt(h_mat: sp.spmatrix, a_mat: sp.spmatrix):
    k = sp.bmat([[h_mat, a_mat.T], [a_mat, None]], format="csc")
    try:
        return splu(k)
    except RuntimeError as exc:  # "Factor is exactly singular"
        raise QPInfeasibleError(f"the KKT matrix is singular ({exc})") from exc


def _newton(lu, g_mat, residuals, s, lam, r_c):
    """The Newton step (dz, dy, ds, dλ) of the perturbed KKT conditions, ``r_c`` the
    complementarity residual, ``lu`` the factorised reduced KKT matrix."""
    r_d, r_p, r_i = residuals
    w = lam / s
    n = g_mat.shape[1]
    d = lu.solve(np.concatenate([-r_d - g_mat.T @ (w * r_i - r_c / s), -r_p]))
    dz, dy = d[:n], d[n:]
    dlam = w * (g_mat @ dz + r_i) - r_c / s
    ds = -(r_c + s * dlam) / lam
    return dz, dy, ds, dlam


def _step_length(v, dv):
    """The largest step in [0, 1] keeping ``v + step · dv`` non-negative."""
    neg = dv < 0.0
    return min(1.0, float(np.min(-v[neg] / dv[neg]))) if neg.any() else 1.0


def _polish(p_mat, q, a_mat, b, g_mat, h, active):
    g_a = g_mat[active]
    eq = sp.vstack([a_mat, g_a], format="csc")
    try:
        lu = _kkt(sp.csc_matrix(p_mat), eq)
    except QPInfeasibleError:
        return None
    n = p_mat.shape[0]
    sol = lu.solve(np.concatenate([-q, b, h[active]]))
    z, lam = sol[:n], sol[n + a_mat.shape[0]:]
    if not (np.all(np.isfinite(sol)) and np.all(lam >= -1e-9)
            and np.all(g_mat @ z - h <= FEASIBILITY_TOL)):
        return None
    return z


def solve_sparse_qp(p_mat: sp.spmatrix, q: np.ndarray, a_mat: sp.spmatrix, b: np.ndarray,
                    g_mat: sp.spmatrix, h: np.ndarray) -> np.ndarray:
    """The minimiser ``z`` (n,); raises :class:`QPInfeasibleError` when none is found.

    ``p_mat`` (n, n), ``a_mat`` (m_eq, n), ``g_mat`` (m_in, n): SciPy sparse matrices.
    """
    p_mat, a_mat, g_mat = (sp.csr_matrix(m) for m in (p_mat, a_mat, g_mat))
    n, m = p_mat.shape[0], g_mat.shape[0]
    scale = max(1.0, float(np.abs(q).max(initial=0.0)), float(np.abs(h).max(initial=0.0)))
    # initial point: the equality-constrained least-squares point, slacks pushed positive
    lu = _kkt(sp.csc_matrix(p_mat + g_mat.T @ g_mat), a_mat)
    sol = lu.solve(np.concatenate([-q + g_mat.T @ h, b]))
    z, y = sol[:n], sol[n:]
    s = h - g_mat @ z
    shift = max(0.0, -s.min(initial=0.0)) + 1.0
    s = s + shift
    lam = np.ones(m)
    for _ in range(_MAX_ITERATIONS):
        r_d = p_mat @ z + q + a_mat.T @ y + g_mat.T @ lam
        r_p = a_mat @ z - b
        r_i = g_mat @ z + s - h
        mu = float(s @ lam) / max(m, 1)
        if not np.isfinite(mu) or mu > _DIVERGED * scale:
            raise QPInfeasibleError(f"the interior-point iterations diverge (μ = {mu:.2e}): "
                                    "the constraints admit no point")
        if (max(np.abs(r_d).max(initial=0.0), np.abs(r_p).max(initial=0.0),
                np.abs(r_i).max(initial=0.0)) < _TOL * scale and mu < _TOL * scale):
            break
        w = lam / s
        lu = _kkt(sp.csc_matrix(p_mat + g_mat.T @ sp.diags(w) @ g_mat), a_mat)
        residuals = (r_d, r_p, r_i)
        ds, dlam = _newton(lu, g_mat, residuals, s, lam, s * lam)[2:]  # predictor
        alpha = min(_step_length(s, ds), _step_length(lam, dlam))
        mu_aff = float((s + alpha * ds) @ (lam + alpha * dlam)) / max(m, 1)
        sigma = (mu_aff / mu) ** 3
        dz, dy, ds, dlam = _newton(lu, g_mat, residuals, s, lam,
                                   s * lam + ds * dlam - sigma * mu)  # corrector
        alpha = 0.99 * min(_step_length(s, ds), _step_length(lam, dlam))
        z, y, lam, s = z + alpha * dz, y + alpha * dy, lam + alpha * dlam, s + alpha * ds
    else:
        raise QPInfeasibleError(f"the interior-point method did not converge in "
                                f"{_MAX_ITERATIONS} iterations (μ = {mu:.2e})")
    polished = _polish(p_mat, q, a_mat, b, g_mat, h, lam > s)
    if polished is not None:
        return polished
    violation = float((g_mat @ z - h).max(initial=0.0))
    if violation > FEASIBILITY_TOL:
        raise QPInfeasibleError(f"the interior-point solution violates a constraint by "
                                f"{violation:.2e}")
    return z
