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


def test_jerk_basis_evaluates_without_matrices_as_with_them():
    """``evaluate`` (knot states, then the cubic) equals the matrices' products at knots,
    between knots and outside the window (clipped)."""
    basis = JerkBasis(t0_s=0.5, dt_s=0.01, n_knot=20)
    jerk = np.random.default_rng(2).normal(size=(20, 2))
    t = np.concatenate([[0.0, 0.5, 0.7, 0.7 + 1e-12, 1.0], np.linspace(0.5, 0.7, 37)])
    for mat, fast in zip(basis.matrices(t), basis.evaluate(jerk, t), strict=True):
        np.testing.assert_allclose(fast, mat @ jerk, rtol=0, atol=1e-15)


def test_sparse_qp_finds_the_constrained_optimum_exactly():
    """min |z − c|² on the plane z₀ + z₁ + z₂ = 1 with z ≤ 0.4: the optimum (by hand,
    KKT) has the two clipped coordinates at 0.4 and the third at 0.2."""
    import scipy.sparse as sp

    from rh2_sim.planning.sparse_qp import solve_sparse_qp

    c = np.array([1.0, 0.9, 0.0])
    z = solve_sparse_qp(2.0 * sp.eye(3), -2.0 * c, sp.csr_matrix(np.ones((1, 3))),
                        np.array([1.0]), sp.eye(3), np.full(3, 0.4))
    np.testing.assert_allclose(z, [0.4, 0.4, 0.2], rtol=0, atol=1e-14)


def test_sparse_qp_refuses_constraints_that_admit_no_point():
    import pytest
    import scipy.sparse as sp

    from rh2_sim.planning.sparse_qp import QPInfeasibleError, solve_sparse_qp

    with pytest.raises(QPInfeasibleError):  # z₀ = 1 and z₀ ≤ 0.5
        solve_sparse_qp(sp.eye(2), np.zeros(2), sp.csr_matrix([[1.0, 0.0]]), np.array([1.0]),
                        sp.csr_matrix([[1.0, 0.0]]), np.array([0.5]))


def test_a_margin_wider_than_the_sole_is_refused_naming_the_margin():
    """No CoM plan keeps the ZMP 7 cm inside a 12 cm wide sole: the sparse QP's
    divergence becomes the planner's one-line refusal."""
    import dataclasses
    from pathlib import Path

    import pytest

    from rh2_sim.planning import HumanoidModel, load_scenario
    from rh2_sim.planning.infeasible import InfeasiblePlanError
    from rh2_sim.planning.planner import schedule_and_com

    here = Path(__file__).resolve().parent
    sc = load_scenario(here.parents[1] / "gaits" / "acyclic_step.toml")
    sc = dataclasses.replace(sc, robot=dataclasses.replace(sc.robot,
                                                           urdf_path=here / "biped_test.urdf"),
                             com=dataclasses.replace(sc.com, zmp_margin_m=0.07))
    with pytest.raises(InfeasiblePlanError, match=r"no CoM plan keeps the ZMP 0\.07 m inside"):
        schedule_and_com(sc, HumanoidModel(sc.robot))


def test_the_sparse_com_qp_is_the_condensed_problems_optimum():
    """The CoM plan equals the optimum of the same QP condensed on the jerks alone (dense
    rows: ZMP = start + (P − h/g A) u) and solved by placo's dense solver, as the planner
    did before: same cost (placo adds 1e-8 |u|²), same hard rows at every knot and control
    sample, rest at both ends — on the acyclic step of the test biped."""
    import dataclasses
    from pathlib import Path

    import placo

    from rh2_sim.planning import HumanoidModel, load_scenario
    from rh2_sim.planning.planner import schedule_and_com
    from rh2_sim.planning.zmp_planner import JERK_WEIGHT, ZMP_WEIGHT, _constraint_times

    here = Path(__file__).resolve().parent
    sc = load_scenario(here.parents[1] / "gaits" / "acyclic_step.toml")
    sc = dataclasses.replace(sc, robot=dataclasses.replace(sc.robot,
                                                           urdf_path=here / "biped_test.urdf"))
    robot = HumanoidModel(sc.robot)
    schedule, plan, control = schedule_and_com(sc, robot)
    basis, start = plan.basis, plan.start_xy_m
    end = schedule.zmp_reference_m(np.array([basis.t_end_s]))[0]
    t = _constraint_times(basis, control)
    p, v, a = basis.matrices(t)
    zmp = p - sc.com.height_m / plan.gravity_m_per_s2 * a
    zero = np.zeros_like(zmp)
    rows = {"x": np.hstack([zmp, zero]), "y": np.hstack([zero, zmp])}
    problem = placo.Problem()
    u = problem.add_variable(2 * basis.n_knot)

    def affine(m, b):
        e = u.expr()
        e.A, e.b = np.ascontiguousarray(m), np.ascontiguousarray(b, dtype=float)
        return e

    polygons, phases = schedule.polygons(), schedule.phase_index(t)
    g_rows, h_rows = [], []
    for k in np.unique(phases):
        sel = phases == k
        for nrm, off in zip(*polygons[k].halfplanes(), strict=True):
            g_rows.append(nrm[0] * rows["x"][sel] + nrm[1] * rows["y"][sel])
            h_rows.append(np.full(sel.sum(), nrm @ start - off + sc.com.zmp_margin_m))
    problem.add_constraint(affine(np.vstack(g_rows), np.concatenate(h_rows)) <= 0.0)
    last = np.vstack([p[-1:], v[-1:], a[-1:]])
    z3 = np.zeros_like(last)
    goal = [end[0] - start[0], 0.0, 0.0, end[1] - start[1], 0.0, 0.0]
    problem.add_constraint(affine(np.block([[last, z3], [z3, last]]), -np.array(goal)) == 0.0)
    target = schedule.zmp_reference_m(t) - start
    problem.add_constraint(affine(np.vstack([rows["x"], rows["y"]]),
                                  -target.T.ravel()) == 0.0).configure("soft", ZMP_WEIGHT)
    n2 = 2 * basis.n_knot
    problem.add_constraint(affine(np.eye(n2), np.zeros(n2)) == 0.0).configure("soft",
                                                                              JERK_WEIGHT)
    problem.solve()
    dense = np.asarray(u.value).reshape(2, -1).T
    np.testing.assert_allclose(plan.jerk_m_per_s3, dense, rtol=0, atol=1e-7)  # [m/s³]
    np.testing.assert_allclose(plan.evaluate(t)[0][:, :2], start + p @ dense, rtol=0,
                               atol=1e-12)  # [m]
