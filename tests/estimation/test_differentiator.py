"""Algebraic differentiators against mathematics: gains, delay, exactness, noise."""

import numpy as np
import pytest

from rh2_sim.errors import ParameterError
from rh2_sim.estimation import (
    AlgebraicDifferentiator,
    CausalFir,
    derivative_weights,
    slope_weights,
    superconvergent_lag,
)

EXACT = 1e-12
POLY_TOL = 1e-9
DT = 0.0024
WINDOWS = (2, 3, 5, 8, 21, 64)


def _run(diff: AlgebraicDifferentiator, signal: np.ndarray) -> np.ndarray:
    return np.array([diff.update(x) for x in signal])


@pytest.mark.parametrize("n", WINDOWS)
def test_slope_zero_dc_and_unit_ramp_gain(n):
    w = slope_weights(n, DT)
    lags = np.arange(n) * DT
    assert abs(w.sum()) < EXACT / DT
    assert abs(w @ (5.0 - lags) - 1.0) < EXACT  # ramp x(t − τ) = 5 + (t − τ) at t = 0
    continuous_limit = 6.0 * ((n - 1) * DT - 2.0 * lags) / ((n - 1) * DT) ** 3 * DT
    if n == 64:  # the discrete form tends to docs/paper-readings.md §2's kernel (6/T³)(T − 2τ) dτ
        assert np.max(np.abs(w - continuous_limit)) < 0.05 * np.max(np.abs(w))


@pytest.mark.parametrize("n", WINDOWS)
def test_slope_delay_is_half_window_on_quadratic(n):
    diff = AlgebraicDifferentiator(window_samples=n)
    diff.reset(DT)
    t = np.arange(100) * DT
    out = _run(diff, 0.3 + 2.0 * t + 7.0 * t**2)
    half = (n - 1) * DT / 2
    assert diff.delay_s == pytest.approx(half, abs=EXACT)
    np.testing.assert_allclose(out[n:], 2.0 + 14.0 * (t[n:] - half), atol=1e-9)


def test_ramp_gain_exact_and_vectorised():
    diff = AlgebraicDifferentiator(window_s=0.024)
    diff.reset(DT)
    slopes = np.linspace(-3.0, 3.0, 12)[np.newaxis, :]
    t = np.arange(40) * DT
    out = _run(diff, [0.1 + slopes * tk for tk in t])
    assert out.shape == (40, 1, 12)
    np.testing.assert_allclose(out[diff.window_samples:, 0, :],
                               np.broadcast_to(slopes, (40 - diff.window_samples, 12)),
                               atol=EXACT, rtol=0)
    assert np.all(np.abs(out[0]) < EXACT)  # pre-filled with the first sample: at rest


@pytest.mark.parametrize(("order", "degree"), [(1, 1), (1, 2), (2, 2), (2, 3), (1, 3)])
@pytest.mark.parametrize("n", (9, 20))
def test_exact_on_polynomials_up_to_degree_plus_one(order, degree, n):
    rng = np.random.default_rng(7)
    diff = AlgebraicDifferentiator(order, window_samples=n, degree=degree)
    diff.reset(DT)
    coef = rng.normal(size=degree + 2)
    p = np.polynomial.Polynomial(coef)
    t = np.arange(n) * DT  # last sample at t_end
    est = diff.weights @ p(t[::-1])
    expected = p.deriv(order)(t[-1] - diff.delay_s)
    assert est == pytest.approx(expected, abs=POLY_TOL * max(1.0, abs(expected)))


def test_reduced_delay_variant_is_faster_and_noisier():
    n = 21
    base = AlgebraicDifferentiator(window_samples=n)
    fast = AlgebraicDifferentiator(window_samples=n, degree=2)
    base.reset(DT)
    fast.reset(DT)
    assert fast.delay_s < 0.6 * base.delay_s
    assert fast.noise_gain > base.noise_gain
    assert superconvergent_lag(n, 1, 1) == pytest.approx((n - 1) / 2)


def test_second_derivative_zero_gain_on_ramps():
    w = derivative_weights(15, DT, 2, 2, 7.0)
    lags = np.arange(15) * DT
    assert abs(w.sum()) * DT**2 < EXACT
    assert abs(w @ lags) * DT**2 < EXACT
    assert w @ (0.5 * lags**2) == pytest.approx(1.0, abs=1e-9)


@pytest.mark.parametrize(("order", "degree"), [(1, 1), (1, 2), (2, 2)])
def test_white_noise_variance_gain_is_sum_of_squared_weights(order, degree):
    rng = np.random.default_rng(2024)
    sigma, n = 5e-5, 11
    diff = AlgebraicDifferentiator(order, window_samples=n, degree=degree)
    diff.reset(DT)
    noise = sigma * rng.standard_normal((4000, 250))
    out = np.array([diff.update(x) for x in noise])[n:]  # drop the pre-filled start
    expected = diff.noise_gain * sigma**2
    # variance estimate over ~1e6 correlated samples: a few percent
    assert out.var() == pytest.approx(expected, rel=0.03)


def test_fir_delay_line_shifts_by_k_samples():
    k = 4
    fir = CausalFir(np.eye(k + 1)[k])
    x = np.arange(20.0)
    y = np.array([fir.update(np.array([xi])) for xi in x])[:, 0]
    np.testing.assert_array_equal(y[k:], x[:-k])


def test_invalid_configuration_raises():
    with pytest.raises(ParameterError):
        AlgebraicDifferentiator(window_samples=5, window_s=0.01)
    with pytest.raises(ParameterError):
        AlgebraicDifferentiator(2, window_samples=5, degree=1)
    with pytest.raises(ParameterError):
        slope_weights(1, DT)
    with pytest.raises(ParameterError):
        AlgebraicDifferentiator(window_samples=5).update(np.zeros(1))
