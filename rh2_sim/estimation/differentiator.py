"""Mboup algebraic differentiators as causal FIR filters (docs/paper-readings.md §2)."""

from __future__ import annotations

import numpy as np

from rh2_sim.errors import ParameterError
from rh2_sim.estimation.fir import CausalFir
from rh2_sim.estimation.kernels import (
    derivative_weights,
    slope_weights,
    superconvergent_lag,
    window_samples,
)

__all__ = ["AlgebraicDifferentiator"]


class AlgebraicDifferentiator:
    """Estimate θ^(k)(t − τ) from the samples of the last window of length T.

    The estimate is the k-th derivative, at lag τ, of the least-squares polynomial of
    degree q fitted over the window (a discrete Jacobi/Mboup estimator). It is exact for
    polynomials of degree ≤ q at any lag and, at the default lag, of degree q + 1 too:

    - ``order=1, degree=1`` (default): the slope form of docs/paper-readings.md §2, delay
      τ = T/2, exact on quadratics' derivative at t − T/2, zero DC gain, unit ramp gain;
    - ``order=2, degree=2``: second derivative, delay T/2;
    - ``order=1, degree=2``: **reduced delay** τ ≈ 0.28 T (exact on cubics), at the price
      of a larger noise gain (see :attr:`noise_gain`).

    Give the window either in samples (``window_samples`` = n, T = (n − 1)·dt) or in seconds
    (``window_s``, converted at :meth:`reset`). ``lag_s`` overrides the default lag.
    Inputs and outputs are arrays of one fixed shape, e.g. ``(n_sim, n_joint)``; the
    output is in [input unit / s^order].
    """

    def __init__(self, order: int = 1, *, window_samples: int | None = None,
                 window_s: float | None = None, degree: int | None = None,
                 lag_s: float | None = None):
        if order not in (1, 2, 3):
            raise ParameterError("order", order, "1, 2 or 3")
        if (window_samples is None) == (window_s is None):
            raise ParameterError("window", (window_samples, window_s),
                                 "exactly one of window_samples, window_s")
        self.order = order
        self.degree = order if degree is None else int(degree)
        if self.degree < order:
            raise ParameterError("degree", degree, f"an integer >= order = {order}")
        self._n_fixed = window_samples
        self._window_s = window_s
        self._lag_s = lag_s
        self._fir: CausalFir | None = None
        self._lag_samples = 0.0
        self._dt_s = 0.0

    def reset(self, dt_s: float) -> None:
        """Build the weights for sampling period ``dt_s`` [s] and clear the buffer."""
        if self._n_fixed is not None:
            n = self._n_fixed
        else:  # __init__: exactly one of window_samples, window_s
            assert self._window_s is not None
            n = window_samples(self._window_s, dt_s, minimum=self.degree + 2)
        if self._lag_s is None:
            lag = superconvergent_lag(n, self.order, self.degree)
        else:
            lag = self._lag_s / dt_s
        if self.order == self.degree == 1 and self._lag_s is None:
            w = slope_weights(n, dt_s)
        else:
            w = derivative_weights(n, dt_s, self.order, self.degree, lag)
        self._fir = CausalFir(w)
        self._lag_samples = lag
        self._dt_s = dt_s

    def update(self, x: np.ndarray) -> np.ndarray:
        """Push a sample and return the derivative estimate (same shape)."""
        return self._require().update(x)

    @property
    def weights(self) -> np.ndarray:
        """FIR weights [1/s^order], newest first, shape (n,)."""
        return self._require().weights

    @property
    def window_samples(self) -> int:
        """Window length n [samples]."""
        return self._require().length

    @property
    def delay_s(self) -> float:
        """Lag τ [s] at which the derivative is estimated."""
        self._require()
        return self._lag_samples * self._dt_s

    @property
    def noise_gain(self) -> float:
        """Σ w²: white noise of variance σ² comes out with variance Σ w² · σ²."""
        return float(np.sum(self.weights**2))

    def _require(self) -> CausalFir:
        if self._fir is None:
            raise ParameterError("AlgebraicDifferentiator", "not reset", "call reset(dt_s)")
        return self._fir
