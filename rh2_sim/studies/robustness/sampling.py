"""Monte Carlo draws (paper Sec. 5.1), one sample at a time from the master seed.

Reading of the garbled σ formula (docs/paper-readings.md §12): each of the twelve physical
parameters p_i is drawn from a normal distribution centred on its nominal value with

    σ_i = min(|p_max,i − p_nom,i|, |p_nom,i − p_min,i|) / 3,

truncated to the stable domain [p_min,i, p_max,i] (by inverse-CDF sampling, no rejection,
so every sample costs one uniform per parameter). A parameter whose nominal value sits on a
bound (f_t = 6.5e-3 on the paper's domain [0, 6.5e-3]) gets σ = 0 and stays nominal.

Inputs and disturbances are not drawn over the paper's ranges (their upper bounds are the
128 × nominal caps of a doubling search; 128 rad at 640 Hz is not a motion). Documented
physical ranges, all uniform (:class:`SignalRanges`): the reference frequency f_u over
[0.5, 5] Hz (up to the benchmark's 5 Hz), its amplitude A_u a uniform fraction in
[0.5, 1] of the amplitude the *nominal* motor can follow at f_u within 80 % of its supply
(:func:`rh2_sim.studies.feasibility.feasible_amplitude_rad`, with the drawn load), the load
amplitude A_d over [0, 25] N·m (up to the benchmark's) and its frequency f_d over
[10, 20] Hz (around the benchmark's 15 Hz, above the joint's ≈ 4.1 Hz antiresonance).

Determinism: sample i uses ``numpy.random.default_rng([seed, i])`` alone, in a fixed order
of draws, so its values and its encoder-noise seed do not depend on batching or workers.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np
from scipy.special import ndtr, ndtri

from rh2_sim.params import TABLE2, JointFixtureParams
from rh2_sim.params.validation import check_positive, check_range
from rh2_sim.studies.feasibility import feasible_amplitude_rad, voltage_budget
from rh2_sim.studies.joint_case import PHYSICAL

__all__ = ["SignalRanges", "McDistribution", "draw_sample"]


def _paper_bounds() -> dict[str, tuple[float, float]]:
    return {r.symbol: (min(r.lower, r.upper), max(r.lower, r.upper)) for r in TABLE2[:12]}


@dataclass(frozen=True)
class SignalRanges:
    """Uniform ranges of the reference and load (see module docstring)."""

    reference_frequency_hz: tuple[float, float] = (0.5, 5.0)
    amplitude_fraction: tuple[float, float] = (0.5, 1.0)
    """A_u as a fraction of the nominal motor's feasible amplitude at f_u [-]."""
    feasibility_headroom: float = 0.8
    """Fraction of the supply voltage the feasible amplitude may use [-]."""
    load_amplitude_nm: tuple[float, float] = (0.0, 25.0)
    load_frequency_hz: tuple[float, float] = (10.0, 20.0)

    def __post_init__(self) -> None:
        for name in ("reference_frequency_hz", "amplitude_fraction", "load_amplitude_nm",
                     "load_frequency_hz"):
            lo, hi = getattr(self, name)
            check_range(f"signals.{name}[0]", lo, 0.0, hi)
        check_positive("signals.reference_frequency_hz[0]", self.reference_frequency_hz[0])
        check_range("signals.feasibility_headroom", self.feasibility_headroom, 1e-6, 1.0)


@dataclass(frozen=True)
class McDistribution:
    """Where the twelve physical parameters are drawn: nominal values and stable domains."""

    bounds: Mapping[str, tuple[float, float]] = field(default_factory=_paper_bounds)
    """Stable domain [p_min, p_max] per physical symbol (default: the paper's Table 2)."""
    signals: SignalRanges = field(default_factory=SignalRanges)

    def __post_init__(self) -> None:
        from rh2_sim.errors import ConfigError
        missing = [s for s in PHYSICAL if s not in self.bounds]
        if missing:
            raise ConfigError(f"stable domain lacks {', '.join(missing)}; "
                              f"it needs all of: {', '.join(PHYSICAL)}")
        for r in TABLE2[:12]:
            lo, hi = self.bounds[r.symbol]
            if not lo <= r.nominal <= hi:
                raise ConfigError(f"stable domain of {r.symbol} [{lo}, {hi}] does not "
                                  f"contain its nominal value {r.nominal}")

    def sigma(self, symbol: str) -> float:
        """σ_i of the module docstring [SI units of the parameter]."""
        nominal = next(r.nominal for r in TABLE2 if r.symbol == symbol)
        lo, hi = self.bounds[symbol]
        return min(hi - nominal, nominal - lo) / 3.0


def _truncated_normal(u: float, mean: float, sigma: float, lo: float, hi: float) -> float:
    """Inverse CDF of N(mean, σ) truncated to [lo, hi] at the uniform ``u``."""
    if sigma <= 0.0:
        return mean
    a, b = ndtr((lo - mean) / sigma), ndtr((hi - mean) / sigma)
    z = ndtri(a + u * (b - a))
    return float(np.clip(mean + sigma * z, lo, hi))


def draw_sample(seed: int, index: int, dist: McDistribution) -> tuple[dict[str, float], int]:
    """Table 2 values (SI) of sample ``index`` and its encoder-noise seed."""
    rng = np.random.default_rng([seed, index])
    values = {}
    for r in TABLE2[:12]:
        lo, hi = dist.bounds[r.symbol]
        values[r.symbol] = _truncated_normal(rng.random(), r.nominal, dist.sigma(r.symbol),
                                             lo, hi)
    s = dist.signals
    f_u = rng.uniform(*s.reference_frequency_hz)
    frac = rng.uniform(*s.amplitude_fraction)
    a_d = rng.uniform(*s.load_amplitude_nm)
    f_d = rng.uniform(*s.load_frequency_hz)
    budget = voltage_budget(JointFixtureParams(), f_u, a_d, f_d)
    values.update(A_u=frac * feasible_amplitude_rad(budget, s.feasibility_headroom), f_u=f_u,
                  A_d=a_d, f_d=f_d)
    noise_seed = int(rng.integers(0, 2**63 - 1))
    return values, noise_seed
