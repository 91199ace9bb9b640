r"""Estimator of F in the ultra-local model ``y^(ν) = F + α u`` (docs/paper-readings.md §3),
ν ∈ {1, 2}.

Derivation (annihilator, window-local time σ ∈ [0, T], σ = 0 the oldest sample). F is
taken constant over the window. Multiply the model by a weight g(σ) that vanishes with
its first ν − 1 derivatives at both ends and integrate by parts ν times: the unknown
initial conditions drop out and

- ν = 1, ``g = σ(T − σ)``, ``∫g = T³/6``:
  ``F̂ = −(6/T³) ∫₀ᵀ [(T − 2σ) y(σ) + α σ(T − σ) u(σ)] dσ``;
- ν = 2, ``g = σ²(T − σ)²``, ``∫g = T⁵/30``, ``g'' = 2(T² − 6Tσ + 6σ²)``:
  ``F̂ = (30/T⁵) ∫₀ᵀ [2(T² − 6Tσ + 6σ²) y(σ) − α σ²(T − σ)² u(σ)] dσ``.

In both, the y-kernel is the least-squares ν-th-derivative kernel (delay T/2) and the
u-kernel is a bump of unit area: F̂ = ŷ^(ν) − α ū, with ū the bump-weighted mean input.
Discretely (:func:`~rh2_sim.estimation.kernels.ultralocal_weights`) the same summation by
parts is done on the sampled y with a zero-order-held u, so F̂ is exact, for any input, on
the sampled plant ``y' = F + α u`` (ν = 1) or ``y'' = F + α u`` (ν = 2).

The ``"derivative"`` form replaces ū by the input at the window's centre, i.e. the paper's
Eq. 9 ``F = θ̂̇ − α v`` with the lag of v aligned with the estimator's delay T/2.
"""

from __future__ import annotations

import numpy as np

from rh2_sim.errors import ParameterError
from rh2_sim.estimation.fir import CausalFir
from rh2_sim.estimation.kernels import ultralocal_weights, window_samples

__all__ = ["UltraLocalEstimator", "F_ESTIMATOR_FORMS"]

F_ESTIMATOR_FORMS = ("integral", "derivative")


class UltraLocalEstimator:
    """F̂(t_k) from the last window of outputs y and inputs u, arrays of one shape.

    Parameters: ``nu`` (1 or 2), ``alpha`` [1/s^ν per input unit], window length
    ``window_s`` [s] (n = round(T/dt) + 1 samples), ``form`` (``"integral"`` or
    ``"derivative"``), and ``input_delay_ticks`` d ≥ 0: the input held over the sampling
    interval ending at tick k is taken to be the command of tick k − 1 − d (d = 0 is the
    paper's pairing of θ̇(t_k) with v(t_{k−1})).
    """

    def __init__(self, nu: int, alpha: float, window_s: float, *, form: str = "integral",
                 input_delay_ticks: int = 0):
        if nu not in (1, 2):
            raise ParameterError("nu", nu, "1 or 2")
        if form not in F_ESTIMATOR_FORMS:
            raise ParameterError("form", form, "one of " + ", ".join(F_ESTIMATOR_FORMS))
        if isinstance(input_delay_ticks, bool) or not isinstance(input_delay_ticks, int) \
                or input_delay_ticks < 0:
            raise ParameterError("input_delay_ticks", input_delay_ticks, "an integer >= 0")
        if not (np.isfinite(alpha) and alpha != 0.0):
            raise ParameterError("alpha", alpha, "a finite non-zero number")
        self.nu, self.alpha, self.window_s = nu, float(alpha), float(window_s)
        self.form, self.input_delay_ticks = form, input_delay_ticks
        self._fir_y: CausalFir | None = None
        self._fir_u: CausalFir | None = None
        self._dt_s = 0.0

    def reset(self, dt_s: float) -> None:
        """Build the kernels for sampling period ``dt_s`` [s] and clear the past."""
        n = window_samples(self.window_s, dt_s, minimum=self.nu + 2)
        w_y, w_u = ultralocal_weights(n, dt_s, self.nu, self.form)
        self._fir_y = CausalFir(w_y)
        self._fir_u = CausalFir(np.concatenate([np.zeros(self.input_delay_ticks), w_u]))
        self._dt_s = dt_s

    def update(self, y: np.ndarray, u_previous: np.ndarray) -> np.ndarray:
        """Push y(t_k) and the command of tick k − 1; return F̂(t_k), same shape.

        At the first call the past is pre-filled with these values (the plant at rest).
        """
        if self._fir_y is None or self._fir_u is None:
            raise ParameterError("UltraLocalEstimator", "not reset", "call reset(dt_s)")
        return self._fir_y.update(y) - self.alpha * self._fir_u.update(u_previous)

    @property
    def window_samples(self) -> int:
        """Window length n [samples]."""
        if self._fir_y is None:
            raise ParameterError("UltraLocalEstimator", "not reset", "call reset(dt_s)")
        return self._fir_y.length

    @property
    def delay_s(self) -> float:
        """Delay T/2 [s] of the estimate (F is estimated at the window's centre)."""
        return 0.5 * (self.window_samples - 1) * self._dt_s
