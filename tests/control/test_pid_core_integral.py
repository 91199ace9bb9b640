"""PidCore's integrator: the plain running sum of e·dt when nothing can saturate, and
conditional integration when a limit clips the output."""

from __future__ import annotations

import math

import numpy as np

from rh2_sim.control.limits import PidCore


def _run(core: PidCore, errors: np.ndarray, dt_s: float) -> list[np.ndarray]:
    core.reset(errors.shape[1:], dt_s)
    zero = np.zeros(errors.shape[1:])
    out = []
    for e in errors:
        core.step(e, zero, zero)
        out.append(core.integral.copy())
    return out


def test_without_limits_the_integral_is_the_running_sum_of_e_dt():
    rng = np.random.default_rng(0)
    errors = rng.normal(scale=0.5, size=(50, 2, 3))  # large errors: far beyond any clip
    dt = 0.0024
    got = _run(PidCore(0.1, 5.0, 0.0, 0.012, math.inf, math.inf), errors, dt)
    expected = np.zeros((2, 3))
    for e, integral in zip(errors, got, strict=True):
        expected = expected + e * dt
        np.testing.assert_array_equal(integral, expected)


def test_with_a_correction_limit_a_saturated_output_stops_integrating():
    errors = np.full((20, 1, 1), 1.0)  # K_P e alone is beyond the 0.05 rad clip
    got = _run(PidCore(0.1, 5.0, 0.0, 0.012, 0.05, math.inf), errors, 0.0024)
    assert float(got[-1][0, 0]) == 0.0
