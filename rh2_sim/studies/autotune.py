"""Tune each controller's gains on a benchmark scenario (``rh2-sim tune``).

Objective: mean |e| over a short window of the scenario (``TuneSettings``), from the same
closed loop as the benchmark; a runaway or non-finite run scores ``PENALTY_RAD``.

Saturation constraint (``max_saturation`` = S < 1): the fraction of ticks with the driver's
voltage clamped must stay ≤ S. That fraction is a step function of the gains (no useful
finite differences), so SLSQP sees the equivalent continuous constraint
``g = 1 − q_{1−S}(|V_demand| / E) ≥ 0``, q the (1 − S) quantile over the window of the
driver's unclamped demand (:class:`~rh2_sim.simulation.VoltageDemandRecorder`):
at most a fraction S of the ticks can exceed the supply exactly when that quantile is ≤ 1,
and unlike a soft count it keeps a gradient however deep the saturation. The true fraction
is checked afterwards on the scenario's full window (``gains_file_tables``). The best
gains of each controller are written, with how they were obtained, as the tables of a gains
file (``rh2-sim tune`` merges them into the scenario's gains file, in a run directory or,
with ``--install``, in ``rh2_sim/data/gains``). Nothing here looks at the paper's numbers.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import asdict, dataclass, replace

import numpy as np

from rh2_sim.control import GAINS_CLASSES, SecondOrderModel, make_controller
from rh2_sim.errors import ConfigError
from rh2_sim.studies.benchmark import simulate_rows_with_demand, window_metrics
from rh2_sim.studies.metrics import JointMetrics
from rh2_sim.studies.scenario import JointScenario
from rh2_sim.studies.tuning import GAIN_SPACES, SqpResult, sqp_minimise

__all__ = ["PENALTY_RAD", "TuneSettings", "gains_file_tables", "saturation_margin",
           "tune_controller", "tune_scenario"]

PENALTY_RAD = 10.0
"""Objective of a diverged or non-finite run [rad]."""
DEMAND_CAP = 100.0
"""|V_demand| / E quantiles are capped here (a runaway's demand carries no direction)."""


def saturation_margin(demand: np.ndarray, max_saturation: float) -> np.ndarray:
    """``1 − q_{1−S}(|demand|)`` per column of ``demand`` (shape (n_tick, n)); ≥ 0 iff at
    most a fraction S of the ticks have |demand| > 1 (up to one tick of interpolation)."""
    q = np.quantile(np.abs(demand), 1.0 - max_saturation, axis=0)
    return 1.0 - np.minimum(np.nan_to_num(q, nan=DEMAND_CAP), DEMAND_CAP)


@dataclass(frozen=True)
class TuneSettings:
    """Evaluation window and SQP settings."""

    pre_roll_s: float = 0.5
    duration_s: float = 2.0
    budget_s: float = 120.0
    """Wall-clock budget per controller [s]."""
    max_iter: int = 25
    fd_step: float = 0.02
    """Forward-difference step in normalised log coordinates (0.02 ≈ 2 % of a decade
    span): large enough to see through the encoder noise of one seeded run."""
    max_saturation: float = 0.05
    """Largest allowed fraction of clamped ticks S [-]; 1 disables the constraint."""

    def __post_init__(self) -> None:
        if not (math.isfinite(self.budget_s) and self.budget_s > 0):
            raise ConfigError(f"budget_s = {self.budget_s!r} is invalid; allowed: a finite "
                              "number > 0 [s]")
        if not 0.0 <= self.max_saturation <= 1.0:
            raise ConfigError(f"max_saturation = {self.max_saturation!r} is invalid; "
                              "allowed: a fraction in [0, 1] (1 = no constraint)")

    @property
    def constrained(self) -> bool:
        return self.max_saturation < 1.0


def tune_controller(scenario: JointScenario, name: str, settings: TuneSettings,
                    model: SecondOrderModel | None = None,
                    on_eval: Callable[[float], None] | None = None) -> tuple[dict, SqpResult]:
    """Tune ``name``'s fields of :data:`GAIN_SPACES`; returns (all gains, SQP result)."""
    space = GAIN_SPACES[name]
    sc = replace(scenario, pre_roll_s=settings.pre_roll_s, duration_s=settings.duration_s)
    defaults = asdict(GAINS_CLASSES[name]())

    def batch(xs: np.ndarray) -> np.ndarray:
        ctrls = [make_controller(name, {**defaults, **space.to_gains(x)}, model=model)
                 for x in xs]
        rec, diverged, demand = simulate_rows_with_demand(sc, ctrls)
        m = window_metrics(rec, sc.pre_roll_s, sc.pre_roll_s + sc.duration_s)
        vals = np.array([r.mean_abs_error_rad for r in m])
        bad = diverged | ~np.isfinite(vals)
        vals = np.where(bad, PENALTY_RAD, np.minimum(vals, PENALTY_RAD))
        if not settings.constrained:
            return vals
        w = rec.time_s >= sc.pre_roll_s - 1e-9
        g = np.where(bad, 1.0 - DEMAND_CAP,
                     saturation_margin(demand[w, :, 0], settings.max_saturation))
        return np.column_stack([vals, g])

    starts = [space.to_x(defaults), np.full(len(space.names), 0.5)]
    res = sqp_minimise(batch, starts, budget_s=settings.budget_s, fd_step=settings.fd_step,
                       max_iter=settings.max_iter, on_eval=on_eval)
    return {**defaults, **space.to_gains(res.x)}, res


def tune_scenario(scenario: JointScenario, names: Sequence[str], settings: TuneSettings,
                  model: SecondOrderModel | None = None,
                  on_eval: Callable[[str, float], None] | None = None,
                  ) -> dict[str, tuple[dict, SqpResult | None]]:
    """Tune every controller of ``names`` (``pid`` has no gains: kept as is)."""
    out: dict[str, tuple[dict, SqpResult | None]] = {}
    for n in names:
        if n not in GAIN_SPACES:
            out[n] = (asdict(GAINS_CLASSES[n]()), None)
            continue
        cb = None if on_eval is None else (lambda f, n=n: on_eval(n, f))
        out[n] = tune_controller(scenario, n, settings, model, cb)
    return out


def gains_file_tables(results: dict[str, tuple[dict, SqpResult | None]], scenario: JointScenario,
                      settings: TuneSettings, check: Mapping[str, JointMetrics] | None = None,
                      ) -> dict[str, dict]:
    """Tables of the gains file: ``[meta]`` then one per controller.

    ``check``: metrics of the tuned gains on the scenario's full benchmark window; their
    mean |e| and saturated fraction are recorded, and with the constraint on,
    ``<name>_constraint_met`` says whether that fraction is ≤ ``max_saturation``.
    """
    meta = {"scenario": scenario.name, "seed": scenario.seed, **asdict(settings)}
    for n, (_, res) in results.items():
        if res is not None:
            meta[f"{n}_objective_rad"] = res.value
            meta[f"{n}_evaluations"] = res.n_evaluations
            meta[f"{n}_stopped_by_budget"] = res.stopped_by_budget
            if settings.constrained:
                meta[f"{n}_tuning_saturation_margin"] = float(res.constraints[0])
        if check is not None and n in check:
            meta[f"{n}_mean_abs_error_rad"] = check[n].mean_abs_error_rad
            meta[f"{n}_saturation_fraction"] = check[n].saturation_fraction
            if settings.constrained:
                meta[f"{n}_constraint_met"] = (check[n].saturation_fraction
                                               <= settings.max_saturation)
    tables = {"meta": {k: (v if not (isinstance(v, float) and math.isinf(v)) else "inf")
                       for k, v in meta.items()}}
    tables.update({n: g for n, (g, _) in results.items()})
    return tables
