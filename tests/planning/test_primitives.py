"""Swing foot, support polygons and the LIPM jerk basis against closed-form results."""

from __future__ import annotations

import numpy as np

from rh2_sim.planning import JerkBasis, SupportPolygon, SwingTrajectory
from rh2_sim.planning.support import sole_corners


def test_swing_apex_endpoints_and_derivatives():
    swing = SwingTrajectory([0.0, 0.1, 0.0], [0.2, 0.1, 0.0], 0.04, 0.7, 0.5)
    pos, vel, acc = swing.evaluate(np.array([0.7, 0.95, 1.2]))
    assert pos[1, 2] == 0.04  # apex exactly at mid-swing
    np.testing.assert_array_equal(pos[2], [0.2, 0.1, 0.0])
    np.testing.assert_allclose(vel[[0, 2]], 0.0, atol=1e-15)
    np.testing.assert_allclose(acc[[0, 2]], 0.0, atol=1e-12)
    t = np.linspace(0.6, 1.3, 7001)
    pos, vel, acc = swing.evaluate(t)
    assert pos[:, 2].max() <= 0.04 + 1e-15
    h = t[1] - t[0]
    np.testing.assert_allclose((pos[2:] - pos[:-2]) / (2 * h), vel[1:-1], atol=1e-4)
    np.testing.assert_allclose((vel[2:] - vel[:-2]) / (2 * h), acc[1:-1], atol=5e-3)


def test_polygon_margin_and_hull():
    rect = SupportPolygon.hull_of(sole_corners([0.0, 0.0], 0.22, 0.12))
    assert rect.margin_m(np.array([0.0, 0.0])) == 0.06
    assert rect.margin_m(np.array([0.2, 0.0])) < 0
    both = SupportPolygon.hull_of(
        np.vstack([sole_corners([0.0, 0.145], 0.22, 0.12), sole_corners([0.2, -0.145], 0.22, 0.12)])
    )
    assert both.vertices.shape == (6, 2)
    np.testing.assert_allclose(both.centroid, [0.1, 0.0], atol=1e-12)


def test_jerk_basis_matches_integration():
    basis = JerkBasis(t0_s=0.5, dt_s=0.01, n_knot=20)
    jerk = np.random.default_rng(1).normal(size=20)
    p, v, a = basis.matrices(np.array([0.5 + 0.2]))
    c = np.zeros(3)
    for u in jerk:  # exact discrete integration of a constant jerk over one step
        dt = basis.dt_s
        c = np.array(
            [
                c[0] + c[1] * dt + c[2] * dt**2 / 2 + u * dt**3 / 6,
                c[1] + c[2] * dt + u * dt**2 / 2,
                c[2] + u * dt,
            ]
        )
    np.testing.assert_allclose([p @ jerk, v @ jerk, a @ jerk], c[:, None], atol=1e-14)
