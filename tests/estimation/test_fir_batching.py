"""A sample's filtered value does not depend on the other samples it is batched with."""

from __future__ import annotations

import numpy as np

from rh2_sim.estimation.fir import CausalFir


def test_result_is_independent_of_batch_composition():
    rng = np.random.default_rng(0)
    w = rng.normal(size=31)
    xs = rng.normal(size=(80, 1000, 1))
    whole, head, one = CausalFir(w), CausalFir(w), CausalFir(w)
    for x in xs:
        a, b, c = whole.update(x), head.update(x[:7]), one.update(x[500:501])
        np.testing.assert_array_equal(a[:7], b)
        np.testing.assert_array_equal(a[500:501], c)


def test_matches_the_convolution():
    rng = np.random.default_rng(1)
    w = rng.normal(size=9)
    x = rng.normal(size=50)
    fir = CausalFir(w)
    out = np.array([fir.update(np.array([v]))[0] for v in x])
    padded = np.concatenate([np.full(w.size - 1, x[0]), x])  # rest before the first sample
    expected = np.convolve(padded, w, mode="valid")
    np.testing.assert_allclose(out, expected, rtol=1e-12, atol=1e-12)


def test_two_columns_sum_as_each_column_alone():
    """From 8 taps on, numpy reduces one column pairwise; the filter's sum over the taps is
    the running sum in slot order for any number of columns (2 columns against 1)."""
    rng = np.random.default_rng(2)
    w = rng.normal(size=9)
    xs = rng.normal(size=(40, 1, 2)) * 10.0 ** rng.integers(-6, 6, size=(40, 1, 2))
    both, left, right = CausalFir(w), CausalFir(w), CausalFir(w)
    for x in xs:
        a = both.update(x)
        np.testing.assert_array_equal(a[:, :1], left.update(x[:, :1]))
        np.testing.assert_array_equal(a[:, 1:], right.update(x[:, 1:]))
