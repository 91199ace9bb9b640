"""Simulate many robustness cases × controllers in one MuJoCo model (one batch).

Row layout: controller k drives rows ``[k n, (k + 1) n)``, one row per case, so the model
holds ``n_controller × n_case`` independent fixtures stepped together. Every row uses the
benchmark's closed loop (:func:`~rh2_sim.simulation.run_closed_loop` with the case's bus,
reference and load); the driver's gains are designed on the nominal actuator (a real driver
is tuned on datasheet values), only the plant varies.

Per-row metrics over the window ``[pre_roll_s, pre_roll_s + duration_s)``:

- ``j_tot`` = mean|e| / mean|θ_d| [-], e = θ_d − θ_l (relative mean tracking error, the
  reading of the paper's undefined J_tot); ``inf`` for a diverged row;
- ``mean_abs_error_rad``, ``max_abs_error_rad`` [rad] and ``saturation_fraction`` [-] from
  :func:`rh2_sim.studies.benchmark.window_metrics`;
- ``diverged``: the loop flagged a runaway (|θ_l| > 100 rad or NaN) or a metric is not finite.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from rh2_sim.bus import BusTiming, PerRowNoise
from rh2_sim.control import JointController, StackedController
from rh2_sim.params import ActuatorParams
from rh2_sim.plant import build_fixture
from rh2_sim.plant.fixture import DEFAULT_PHYSICS_STEP_S
from rh2_sim.simulation import Sinusoid, SinusoidalLoad, run_closed_loop
from rh2_sim.studies.benchmark import window_metrics
from rh2_sim.studies.joint_case import Case

__all__ = ["RowMetrics", "simulate_cases"]


@dataclass(frozen=True)
class RowMetrics:
    """Metrics of every (controller, case), arrays of shape (n_controller, n_case)."""

    j_tot: np.ndarray
    mean_abs_error_rad: np.ndarray
    max_abs_error_rad: np.ndarray
    saturation_fraction: np.ndarray
    diverged: np.ndarray


def _column(cases: Sequence[Case], attr: str, n_ctrl: int) -> np.ndarray:
    col = np.array([getattr(c, attr) for c in cases], dtype=float)
    return np.tile(col, n_ctrl)[:, None]


def simulate_cases(cases: Sequence[Case], controllers: Sequence[JointController],
                   noise_seeds: Sequence[int], *, pre_roll_s: float, duration_s: float,
                   physics_step_s: float = DEFAULT_PHYSICS_STEP_S,
                   design: ActuatorParams | None = None,
                   integrator: str = "implicitfast") -> RowMetrics:
    """Run every case under every controller; return their :class:`RowMetrics`.

    ``noise_seeds[i]`` seeds case i's encoder noise (the same sequence for every controller:
    common random numbers). ``design``: the actuator the drivers are tuned for (default:
    Table 2 nominal). ``physics_step_s`` and ``integrator``: the fixture's numerics
    (:func:`~rh2_sim.plant.fixture.build_fixture_spec`). Runaways are flagged, never raised.
    """
    n_case, n_ctrl = len(cases), len(controllers)
    design = ActuatorParams() if design is None else design
    fixtures = [c.fixture for c in cases] * n_ctrl
    buses = [c.bus for c in cases] * n_ctrl
    plant = build_fixture(fixtures, buses, physics_step_s=physics_step_s, design=design,
                          integrator=integrator)
    timing = BusTiming.build(buses, plant.shape, physics_step_s)
    sigma = np.array([[b.encoder_noise_rad] for b in buses])
    noise = PerRowNoise(sigma, list(noise_seeds) * n_ctrl)
    reference = Sinusoid(_column(cases, "reference_amplitude_rad", n_ctrl),
                         _column(cases, "reference_frequency_hz", n_ctrl))
    load = SinusoidalLoad(_column(cases, "load_amplitude_nm", n_ctrl),
                          _column(cases, "load_frequency_hz", n_ctrl), plant.shape)
    stack = StackedController(controllers, [n_case] * n_ctrl)
    rec, runaway = run_closed_loop(plant, stack, reference, timing, noise,
                                   pre_roll_s + duration_s, load=load,
                                   raise_on_divergence=False)
    stop_s = pre_roll_s + duration_s
    with np.errstate(all="ignore"):
        metrics = window_metrics(rec, pre_roll_s, stop_s)
        ref_scale = np.abs(rec.window(pre_roll_s, stop_s).reference_rad[..., 0]).mean(axis=0)
        mean_e = np.array([m.mean_abs_error_rad for m in metrics])
        j_tot = mean_e / ref_scale
    diverged = runaway[:, 0] | ~np.isfinite(j_tot)
    j_tot = np.where(diverged, np.inf, j_tot)
    shape = (n_ctrl, n_case)
    return RowMetrics(
        j_tot=j_tot.reshape(shape),
        mean_abs_error_rad=mean_e.reshape(shape),
        max_abs_error_rad=np.array([m.max_abs_error_rad for m in metrics]).reshape(shape),
        saturation_fraction=np.array([m.saturation_fraction for m in metrics]).reshape(shape),
        diverged=diverged.reshape(shape),
    )
