"""The Monte Carlo study definition and one batch of it (runs in a worker process).

Samples are split into fixed batches of ``batch_size`` consecutive indices; batch k is one
MuJoCo model holding samples ``[k b, (k + 1) b)`` × every controller
(:func:`~rh2_sim.studies.joint_case_batch.simulate_cases`). Each sample's values and noise seed come
from :func:`~rh2_sim.studies.robustness.sampling.draw_sample` by its index alone.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np
import pyarrow as pa

from rh2_sim.control import SecondOrderModel
from rh2_sim.errors import ConfigError
from rh2_sim.params import BusParams, friction_bias_on_purpose
from rh2_sim.physics_steps import MC_PHYSICS_STEP_S
from rh2_sim.plant.fixture import INTEGRATORS
from rh2_sim.studies.batch_store import BatchedSamples
from rh2_sim.studies.benchmark import check_names
from rh2_sim.studies.gains import build_controllers
from rh2_sim.studies.joint_case import SYMBOLS, Case, make_case
from rh2_sim.studies.joint_case_batch import simulate_cases
from rh2_sim.studies.robustness.sampling import McDistribution, draw_sample

__all__ = ["McStudy", "run_batch", "STUDY_PHYSICS_STEP_S", "STUDY_INTEGRATOR"]

STUDY_PHYSICS_STEP_S = MC_PHYSICS_STEP_S
"""The study's MuJoCo step [s] (:data:`rh2_sim.physics_steps.MC_PHYSICS_STEP_S`, 0.2 ms)."""
STUDY_INTEGRATOR = "euler"
"""The study's MuJoCo integrator (the benchmark's: implicitfast). Step and integrator are
chosen for throughput; their convergence table on J_tot (``python scripts/bench.py --only
mc_steps``, docs/performance.md) gives the per-sample change against a 0.05 ms reference."""


@dataclass(frozen=True)
class McStudy(BatchedSamples):
    """Everything that determines the results of a Monte Carlo study."""

    samples: int = 1000
    seed: int = 0
    controllers: tuple[str, ...] = ("pidff", "ipid")
    batch_size: int = 100
    """Samples per batch (one MuJoCo model each); part of the study's identity."""
    bus: BusParams = field(default_factory=BusParams)
    """Nominal bus (cycle, noise σ); T_sc and T_ca are drawn."""
    pre_roll_s: float = 1.0
    """Settling period before the measured window [s]."""
    duration_s: float = 10.0
    """Measured window [s]."""
    distribution: McDistribution = field(default_factory=McDistribution)
    gains: Mapping[str, Mapping] = field(default_factory=dict)
    """Per-controller gains (missing: the controller's defaults)."""
    pidff_model: SecondOrderModel | None = None
    """PID+FF's identified model (None: its nominal stand-in)."""
    valid_j_tot: float = 0.2
    """A sample is valid when J_tot ≤ this [-] (paper: 0.2)."""
    physics_step_s: float = STUDY_PHYSICS_STEP_S
    """MuJoCo step [s]; must divide the control cycle. Drawn delays are rounded to it."""
    integrator: str = STUDY_INTEGRATOR
    """MuJoCo integrator, a key of :data:`rh2_sim.plant.fixture.INTEGRATORS`."""

    def __post_init__(self) -> None:
        object.__setattr__(self, "controllers", check_names(list(self.controllers)))
        for name in ("samples", "batch_size"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, int) or v < 1:
                raise ConfigError(f"{name} = {v!r} is invalid; allowed: an integer >= 1")
        if isinstance(self.seed, bool) or not isinstance(self.seed, int) or self.seed < 0:
            raise ConfigError(f"seed = {self.seed!r} is invalid; allowed: an integer >= 0")
        if not (0 < self.duration_s < math.inf and 0 <= self.pre_roll_s < math.inf
                and self.valid_j_tot > 0):
            raise ConfigError("need duration_s > 0, pre_roll_s >= 0 (both finite, in s) and "
                              "valid_j_tot > 0; got "
                              f"{self.duration_s!r}, {self.pre_roll_s!r}, {self.valid_j_tot!r}")
        step, cycle = self.physics_step_s, self.bus.cycle_s
        n = round(cycle / step) if isinstance(step, float | int) and step > 0 else 0
        if n < 1 or abs(n * step - cycle) > 1e-9 * cycle:
            raise ConfigError(f"physics_step_s = {step!r} is invalid; allowed: a positive "
                              f"divisor of the control cycle {cycle:g} s (e.g. 0.0001, 0.0002)")
        if self.integrator not in INTEGRATORS:
            raise ConfigError(f"integrator = {self.integrator!r} is invalid; allowed: "
                              + " or ".join(INTEGRATORS))

    def manifest(self) -> dict:
        """JSON-ready definition (a resume must match it)."""
        d = asdict(self)
        d["distribution"]["bounds"] = {k: list(v) for k, v in d["distribution"]["bounds"].items()}
        d["distribution"]["signals"] = {k: list(v) if isinstance(v, tuple) else v
                                        for k, v in d["distribution"]["signals"].items()}
        d["controllers"] = list(self.controllers)
        d["gains"] = {k: dict(v) for k, v in self.gains.items()}
        return d


def run_batch(study: McStudy, k: int) -> pa.Table:
    """Simulate batch ``k``: one row per (sample, controller), sample-major order."""
    idx = list(study.batch_indices(k))
    draws = [draw_sample(study.seed, i, study.distribution) for i in idx]
    base = Case(bus=study.bus)
    with friction_bias_on_purpose():  # drawn |ΔC_t| > C_t is legal, flagged in the results
        cases = [make_case(values, base, study.physics_step_s) for values, _ in draws]
    ctrls = build_controllers(study.controllers, dict(study.gains), study.pidff_model)
    m = simulate_cases(cases, ctrls, [s for _, s in draws], pre_roll_s=study.pre_roll_s,
                       duration_s=study.duration_s, physics_step_s=study.physics_step_s,
                       integrator=study.integrator)
    n_c, n_s = len(study.controllers), len(idx)
    cols: dict[str, Any] = {
        "sample": np.repeat(np.array(idx, dtype=np.int64), n_c),
        "controller": np.tile(np.array(study.controllers), n_s),
        "batch": np.full(n_s * n_c, k, dtype=np.int64),
    }
    for symbol in SYMBOLS:  # the values actually simulated (delays rounded, floors applied)
        cols[symbol] = np.repeat([c.values()[symbol] for c in cases], n_c)
    cols["noise_seed"] = np.repeat(np.array([s for _, s in draws], dtype=np.uint64), n_c)
    for name in ("j_tot", "mean_abs_error_rad", "max_abs_error_rad", "saturation_fraction",
                 "diverged"):
        cols[name] = getattr(m, name).T.reshape(-1)  # (n_ctrl, n_s) -> sample-major
    cols["valid"] = cols["j_tot"] <= study.valid_j_tot
    return pa.table(cols)
