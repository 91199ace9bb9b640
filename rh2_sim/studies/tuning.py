"""Gain tuning by constrained SQP (scipy SLSQP, the counterpart of the paper's fmincon).

Gains are searched in normalised log coordinates x ∈ [0, 1]ⁿ (bounds are SLSQP box
constraints); the objective is evaluated in batches, so the point and its n forward
differences are one simulation of n + 1 stacked joints. A run is deterministic: fixed
noise seed, fixed starts (the defaults, then the centre of the box), no random restarts.
The time budget stops SLSQP between evaluations; the best point seen is returned.

Inequality constraints ``g(x) ≥ 0`` come from the same batch: ``batch_fun`` then returns
shape (k, 1 + m), objective first. Their gradients are the same forward differences. The
best point is the lowest objective among the points with every ``g ≥ −constraint_tol``; if
no evaluated point is feasible, the one with the smallest worst violation (and
``feasible`` False).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy.optimize import minimize

__all__ = ["GAIN_SPACES", "GainSpace", "SqpResult", "sqp_minimise"]


@dataclass(frozen=True)
class GainSpace:
    """Log-scaled box of the tuned fields of one controller: name → (low, high)."""

    bounds: dict[str, tuple[float, float]]

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(self.bounds)

    def to_gains(self, x: np.ndarray) -> dict[str, float]:
        """Normalised point → gains dict (x clipped to [0, 1])."""
        x = np.clip(np.asarray(x, dtype=float), 0.0, 1.0)
        return {k: float(10 ** (math.log10(lo) + xi * (math.log10(hi) - math.log10(lo))))
                for xi, (k, (lo, hi)) in zip(x, self.bounds.items(), strict=True)}

    def to_x(self, gains: dict[str, float]) -> np.ndarray:
        """Gains dict → normalised point, clipped into the box."""
        out = [(math.log10(min(max(gains[k], lo), hi)) - math.log10(lo))
               / (math.log10(hi) - math.log10(lo)) for k, (lo, hi) in self.bounds.items()]
        return np.array(out)


GAIN_SPACES: dict[str, GainSpace] = {
    "hlpid": GainSpace({"kp": (0.01, 5.0), "ki": (0.01, 50.0), "kd": (1e-4, 0.1)}),
    "pidff": GainSpace({"kp": (0.01, 5.0), "ki": (0.01, 50.0), "kd": (1e-4, 0.1)}),
    "ipid": GainSpace({"alpha": (20.0, 5000.0), "kp": (1e-3, 2.0), "ki": (1e-3, 20.0),
                       "kd": (1e-4, 0.05)}),
    "ipid2": GainSpace({"alpha": (100.0, 2e4), "kp": (1e-3, 5.0), "ki": (1e-3, 20.0),
                        "kd": (1e-4, 0.05)}),
    "adrc": GainSpace({"b0": (100.0, 1e4), "controller_bandwidth_rad_s": (2.0, 150.0),
                       "observer_bandwidth_rad_s": (20.0, 800.0)}),
}
"""Tuned fields and their bounds per controller (``pid`` has no gains)."""


@dataclass(frozen=True)
class SqpResult:
    """Best point found."""

    x: np.ndarray
    value: float
    n_evaluations: int
    """Objective values computed (a batch of k points counts k)."""
    stopped_by_budget: bool
    message: str
    constraints: np.ndarray = field(default_factory=lambda: np.zeros(0))
    """g(x) at the returned point (shape (m,), empty if unconstrained)."""
    feasible: bool = True
    """Every g(x) ≥ −constraint_tol at the returned point."""


class _Budget(Exception):
    pass


def sqp_minimise(batch_fun: Callable[[np.ndarray], np.ndarray], starts: list[np.ndarray], *,
                 budget_s: float = math.inf, fd_step: float = 0.02, max_iter: int = 30,
                 constraint_tol: float = 1e-6,
                 on_eval: Callable[[float], None] | None = None) -> SqpResult:
    """Minimise over [0, 1]ⁿ by SLSQP from each of ``starts``; return the best point.

    ``batch_fun(X)`` evaluates the objective at the rows of X (shape (k, n)) and returns
    shape (k,), or (k, 1 + m) with m inequality constraints ``g ≥ 0`` after the objective.
    The gradients are forward differences of step ``fd_step`` (backward where the step
    would leave the box), computed in the same batch as the point.
    """
    t_end = time.perf_counter() + budget_s
    best: dict[str, Any] = {"x": np.asarray(starts[0], float), "key": (math.inf, math.inf),
                            "g": None, "n": 0}
    cache: dict[bytes, tuple[np.ndarray, np.ndarray]] = {}

    def rank(v: np.ndarray) -> tuple[float, float]:
        """(worst violation beyond the tolerance, objective): feasible points first."""
        worst = max(0.0, float(-v[1:].min()) - constraint_tol) if len(v) > 1 else 0.0
        return (worst, float(v[0])) if worst > 0 else (0.0, float(v[0]))

    def both(x):
        x = np.clip(np.asarray(x, float), 0.0, 1.0)
        key = x.tobytes()
        if key in cache:
            return cache[key]
        if time.perf_counter() > t_end:
            raise _Budget
        h = np.where(x + fd_step <= 1.0, fd_step, -fd_step)
        pts = np.vstack([x, x + np.diag(h)])
        vals = np.asarray(batch_fun(pts), float).reshape(len(pts), -1)
        best["n"] += len(pts)
        for p, v in zip(pts, vals, strict=True):
            r = rank(v)
            if r < best["key"]:
                best.update(x=p.copy(), key=r, g=v[1:].copy())
        cache[key] = (vals[0], (vals[1:] - vals[0]) / h[:, None])
        if on_eval is not None:
            on_eval(best["key"][1])
        return cache[key]

    m = None
    stopped, msg = False, ""
    for x0 in starts:
        try:
            m = len(both(x0)[0]) - 1 if m is None else m
            # copies: SLSQP keeps and overwrites the arrays it is given, and the cache
            # holds views of one array per point
            cons = [] if m == 0 else [{"type": "ineq", "fun": lambda x: both(x)[0][1:].copy(),
                                       "jac": lambda x: both(x)[1][:, 1:].T.copy()}]
            res = minimize(lambda x: float(both(x)[0][0]), np.clip(x0, 0, 1),
                           jac=lambda x: both(x)[1][:, 0].copy(), method="SLSQP",
                           bounds=[(0.0, 1.0)] * len(x0), constraints=cons,
                           options={"maxiter": max_iter, "ftol": 1e-9})
            msg = str(res.message)
        except _Budget:
            stopped, msg = True, "time budget reached"
            break
    g = np.zeros(0) if best["g"] is None else best["g"]
    return SqpResult(best["x"], best["key"][1], best["n"], stopped, msg, g,
                     best["key"][0] == 0.0)
