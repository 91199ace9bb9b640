r"""Input–output identification of ``a₁ θ̈_l + a₂ θ̇_l + a₃ θ_l = v(t − d)`` (Sec. 4.3).

Method (modulating functions, the annihilator idea of the algebraic estimators): multiply
the model by a window g(σ) = σ⁴(T − σ)⁴ that vanishes with its first three derivatives at
both ends and integrate by parts, so the derivatives move onto g and no noisy numerical
derivative of θ_l is formed:

``a₁ ∫ g'' θ_l − a₂ ∫ g' θ_l + a₃ ∫ g θ_l = ∫ g v(· − d)``.

Each window position (every sample) gives one linear equation; a₁, a₂, a₃ are their least
squares solution. The integrals are sums over the samples (the rectangle rule is
fourth-order accurate because g'·θ and g'''·θ vanish at the ends). The set-point v is known
exactly and stays on the right-hand side. With ``max_input_delay_s > 0`` the delay d is
searched over whole samples and the best fit kept.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from rh2_sim.errors import ParameterError
from rh2_sim.params import table2_row

__all__ = ["SecondOrderModel", "identify_second_order"]


@dataclass(frozen=True)
class SecondOrderModel:
    """Identified model ``a1 θ̈ + a2 θ̇ + a3 θ = v(t − input_delay_s)`` (v, θ in rad)."""

    a1: float
    """Inertia-like coefficient [s²]."""
    a2: float
    """Damping-like coefficient [s]."""
    a3: float
    """Static gain inverse [-] (1 for a joint whose link settles on its set-point)."""
    input_delay_s: float = 0.0
    """Delay d from the recorded set-point to the recorded link position [s]."""
    r_squared: float = 1.0
    """Coefficient of determination of the fit [-]."""
    rms_residual_rad: float = 0.0
    """RMS equation residual, in set-point units [rad]."""

    def __post_init__(self) -> None:
        for name in ("a1", "a2", "a3", "input_delay_s", "r_squared", "rms_residual_rad"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int | float) \
                    or not math.isfinite(value):
                raise ParameterError(f"model.{name}", value, "a finite number")
        if self.input_delay_s < 0:
            raise ParameterError("model.input_delay_s", self.input_delay_s, "a number >= 0")

    @classmethod
    def nominal(cls) -> SecondOrderModel:
        """The rigid-driver reading of Table 2: ``a1 = J_l/c``, ``a2 = 0``, ``a3 = 1``.

        With the motor following its set-point, θ̈_l = (c/J_l)(v − θ_l); a stand-in until the
        identified model (from the plant) is loaded.
        """
        return cls(a1=table2_row("J_l").nominal / table2_row("c").nominal, a2=0.0, a3=1.0)

    def feedforward(self, position: np.ndarray, velocity: np.ndarray,
                    acceleration: np.ndarray) -> np.ndarray:
        """Inverse model on the reference: ``a1 θ̈_d + a2 θ̇_d + a3 θ_d`` [rad]."""
        return self.a1 * acceleration + self.a2 * velocity + self.a3 * position


def _kernels(n: int, dt_s: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Samples of g, g', g'' over a window of n samples, times dt (quadrature weights)."""
    t_s = (n - 1) * dt_s
    s = np.polynomial.Polynomial([0.0, 1.0])
    g = (s * (t_s - s)) ** 4 / t_s**8
    sig = np.arange(n) * dt_s
    return g(sig) * dt_s, g.deriv(1)(sig) * dt_s, g.deriv(2)(sig) * dt_s


def _fit(v: np.ndarray, y: np.ndarray, kernels, delay: int):
    g0, g1, g2 = kernels
    cols: list[list[np.ndarray]] = [[], [], []]
    rhs = []
    for yc, vc in zip(y.T, v.T, strict=True):
        y_c, v_c = yc[delay:], vc[: vc.size - delay]
        # np.convolve flips its kernel: reverse g so that sums are ∫ g(σ) x(σ) dσ
        cols[0].append(np.convolve(y_c, g2[::-1], "valid"))
        cols[1].append(-np.convolve(y_c, g1[::-1], "valid"))
        cols[2].append(np.convolve(y_c, g0[::-1], "valid"))
        rhs.append(np.convolve(v_c, g0[::-1], "valid"))
    a_mat = np.column_stack([np.concatenate(c) for c in cols])
    b = np.concatenate(rhs)
    coef, *_ = np.linalg.lstsq(a_mat, b, rcond=None)
    resid = a_mat @ coef - b
    return coef, resid, b, float(g0.sum())


def identify_second_order(setpoint: np.ndarray, link_position: np.ndarray, dt_s: float, *,
                          window_s: float = 0.1, input_delay_s: float = 0.0,
                          max_input_delay_s: float = 0.0) -> SecondOrderModel:
    """Fit a :class:`SecondOrderModel` to recorded set-point and link position [rad].

    ``setpoint`` and ``link_position``: shape (n_samples,) or (n_samples, n_records) (all
    records the same system), sampled every ``dt_s`` [s]. ``window_s``: modulating-window
    length T [s], roughly half the period of the fastest dynamics to be fitted. The input
    delay is ``input_delay_s``, or, if ``max_input_delay_s`` > 0, the best whole-sample
    delay in ``[input_delay_s, max_input_delay_s]``.
    """
    v = np.asarray(setpoint, dtype=float)
    y = np.asarray(link_position, dtype=float)
    if v.shape != y.shape or v.ndim not in (1, 2):
        raise ParameterError("setpoint/link_position shapes", (v.shape, y.shape),
                             "two equal shapes (n_samples,) or (n_samples, n_records)")
    v, y = v.reshape(v.shape[0], -1), y.reshape(y.shape[0], -1)
    if not (math.isfinite(dt_s) and dt_s > 0):
        raise ParameterError("dt_s", dt_s, "a finite number > 0")
    n = int(round(window_s / dt_s)) + 1
    if n < 9:
        raise ParameterError("window_s", window_s, f"at least 8 samples (>= {8 * dt_s:g} s)")
    d_lo = int(round(input_delay_s / dt_s))
    d_hi = max(d_lo, int(round(max_input_delay_s / dt_s)))
    if v.shape[0] < n + d_hi + 3:
        raise ParameterError("n_samples", v.shape[0], f"more than {n + d_hi + 3} (window + delay)")
    kernels = _kernels(n, dt_s)
    best = None
    for d in range(d_lo, d_hi + 1):
        coef, resid, b, g_area = _fit(v, y, kernels, d)
        if best is None or resid @ resid < best[1] @ best[1]:
            best = (coef, resid, b, g_area, d)
    assert best is not None  # d_lo <= d_hi
    coef, resid, b, g_area, d = best
    ss_tot = float(np.sum((b - b.mean()) ** 2))
    r2 = 1.0 - float(resid @ resid) / ss_tot if ss_tot > 0 else 0.0
    return SecondOrderModel(a1=float(coef[0]), a2=float(coef[1]), a3=float(coef[2]),
                            input_delay_s=d * dt_s, r_squared=r2,
                            rms_residual_rad=float(np.sqrt(np.mean(resid**2))) / g_area)
