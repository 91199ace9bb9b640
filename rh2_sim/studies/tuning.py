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
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy.optimize import minimize

from rh2_sim.control import registry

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


class _GainSpaces(Mapping):
    """Controller name → its :class:`GainSpace`, for every registered controller with
    tuning bounds (:attr:`~rh2_sim.control.spec.ControllerSpec.tuning_bounds`), live."""

    def __getitem__(self, name: str) -> GainSpace:
        if name not in self._names():
            raise KeyError(name)
        return GainSpace(dict(registry.get(name).tuning_bounds))

    def __iter__(self) -> Iterator[str]:
        return iter(self._names())

    def __len__(self) -> int:
        return len(self._names())

    @staticmethod
    def _names() -> tuple[str, ...]:
        return tuple(s.name for s in registry.specs() if s.tunable)


GAIN_SPACES: Mapping[str, GainSpace] = _GainSpaces()
"""Tuned fields and their bounds per controller, from the registry (``pid`` has no gains)."""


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
