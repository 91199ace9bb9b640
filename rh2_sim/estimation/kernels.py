"""FIR weights of the Mboup algebraic estimators, discretised by least squares.

Every kernel is returned **newest first**: ``w[j]`` multiplies the sample ``x(t − j·dt)``,
``j = 0 … n − 1``; the window spans ``T = (n − 1)·dt``. The continuous estimators of the
article (docs/paper-readings.md §2) are the limits of these discrete least-squares forms,
which, unlike a trapezoidal discretisation of the integrals, are exact on sampled
polynomials for any n.

- :func:`derivative_weights` — order-k derivative of the degree-q least-squares polynomial
  over the window, evaluated at a lag τ. For ``k = q = 1`` this is the slope form
  ``θ̂̇(t) = (6/T³)∫₀ᵀ (T − 2τ) θ(t − τ) dτ`` (:func:`slope_weights`, closed form).
- :func:`superconvergent_lag` — the lag at which that estimate is also exact on polynomials
  of degree q + 1 (the discrete analogue of Mboup's Jacobi-root delay): the window centre for
  ``q = k``, a smaller lag (reduced delay) for ``q = k + 1``.
- :func:`ultralocal_weights` — the annihilator kernels of the ultra-local F estimator.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.polynomial import Polynomial
from numpy.polynomial import legendre as leg

from rh2_sim.errors import ParameterError

__all__ = [
    "window_samples",
    "slope_weights",
    "derivative_weights",
    "superconvergent_lag",
    "ultralocal_weights",
]


def window_samples(window_s: float, dt_s: float, minimum: int = 2) -> int:
    """Number of samples n of a window of ``window_s`` seconds: ``round(T/dt) + 1``."""
    if not (math.isfinite(window_s) and window_s > 0.0):
        raise ParameterError("window_s", window_s, "a finite number > 0")
    if not (math.isfinite(dt_s) and dt_s > 0.0):
        raise ParameterError("dt_s", dt_s, "a finite number > 0")
    return max(int(minimum), int(round(window_s / dt_s)) + 1)


def _check_window(n: int, degree: int) -> None:
    if isinstance(n, bool) or not isinstance(n, int | np.integer) or n < degree + 1:
        raise ParameterError("window_samples", n, f"an integer >= {degree + 1} (degree + 1)")


def slope_weights(n: int, dt_s: float) -> np.ndarray:
    """Least-squares slope over n samples [1/s], shape (n,), newest first.

    ``w_j = 12((n − 1)/2 − j) / (n(n² − 1) dt)``: zero DC gain, unit ramp gain, and for any
    signal the slope of the best line, i.e. ``θ̇(t − T/2)`` exactly on quadratics.
    """
    _check_window(n, 1)
    j = np.arange(n, dtype=float)
    return 12.0 * ((n - 1) / 2.0 - j) / (n * (n * n - 1.0) * dt_s)


def _scaled_abscissa(n: int) -> tuple[np.ndarray, float, float]:
    """Sample positions x_j ∈ [−1, 1] (x = 1 newest), centre c and half-width h [samples]."""
    c = (n - 1) / 2.0
    h = max(c, 1.0)
    return (c - np.arange(n, dtype=float)) / h, c, h


def derivative_weights(n: int, dt_s: float, order: int, degree: int,
                       lag_samples: float) -> np.ndarray:
    """Weights [1/s^order] of the order-k derivative at lag τ of a degree-q LS fit.

    Exact, ``Σ w_j p(t − j dt) = p^(k)(t − τ)``, for every polynomial p of degree ≤ q;
    ``lag_samples`` is τ/dt (fractional allowed). Shape (n,), newest first.
    """
    if order < 0 or degree < order:
        raise ParameterError("degree", degree, f"an integer >= order = {order}")
    _check_window(n, degree)
    x, c, h = _scaled_abscissa(n)
    x0 = (c - lag_samples) / h
    pinv = np.linalg.pinv(leg.legvander(x, degree))  # Legendre basis: well conditioned
    row = np.array([leg.legval(x0, leg.legder(np.eye(degree + 1)[i], order)) if i >= order
                    else 0.0 for i in range(degree + 1)])
    return row @ pinv / (h * dt_s) ** order


def superconvergent_lag(n: int, order: int, degree: int) -> float:
    """Smallest lag [samples] at which the estimator is exact on degree ``degree + 1`` too.

    The error on ``x^(q+1)`` is the k-th derivative of the LS residual, a polynomial of
    degree q + 1 − k; its root nearest the newest sample is returned.
    """
    if degree == order:  # linear error polynomial, odd about the centre
        _check_window(n, degree)
        return (n - 1) / 2.0
    _check_window(n, degree + 1)
    x, c, h = _scaled_abscissa(n)
    coef = np.linalg.lstsq(np.vander(x, degree + 1, increasing=True), x ** (degree + 1),
                           rcond=None)[0]
    resid = Polynomial(np.append(-coef, 1.0)).deriv(order)
    roots = resid.roots()
    real = np.real(roots[(np.abs(np.imag(roots)) < 1e-9) & (np.abs(roots) <= 1.0 + 1e-9)])
    return float(c - h * np.max(real))


def ultralocal_weights(n: int, dt_s: float, nu: int,
                       form: str = "integral") -> tuple[np.ndarray, np.ndarray]:
    """Kernels (w_y, w_u) of ``F̂ = Σ w_y[j] y_{k−j} − α Σ w_u[i] u_i``, newest first.

    ``w_y`` (shape (n,)) is the LS ν-th-derivative kernel (degree ν, delay T/2). ``w_u``
    (shape (n − 1,)) weights the inputs held over the n − 1 sampling intervals of the window,
    newest interval first, and sums to 1. ``form="integral"`` gives the annihilator kernel
    (exact for any zero-order-held input); ``"derivative"`` puts all the weight at the
    window's centre (F̂ = θ̂^(ν) − α u(t − T/2), exact for an input constant over the window).
    """
    if nu not in (1, 2):
        raise ParameterError("nu", nu, "1 or 2")
    w_y = derivative_weights(n, dt_s, nu, nu, (n - 1) / 2.0)
    c_old = w_y[::-1]
    cum = np.cumsum(c_old)
    if nu == 1:  # Σ c y = Σ G_i Δy_i, G = −C;  Δy_i = dt (F + α u_i)
        w_old = -dt_s * cum[: n - 1]
    else:  # Σ c y = Σ H_i Δ²y_i, H = ΣC;  Δ²y_i = dt² (F + α (u_i + u_{i+1})/2)
        h_i = np.cumsum(cum)[: n - 2]
        w_old = 0.5 * dt_s**2 * (np.append(h_i, 0.0) + np.insert(h_i, 0, 0.0))
    if form == "derivative":
        mu = float(np.arange(n - 1) @ w_old / w_old.sum())
        lo = int(math.floor(mu))
        w_old = np.zeros(n - 1)
        w_old[lo] = 1.0 - (mu - lo)
        if lo + 1 < n - 1:
            w_old[lo + 1] += mu - lo
    elif form != "integral":
        raise ParameterError("form", form, "one of integral, derivative")
    return w_y, w_old[::-1].copy()
