"""CoM planning with the cart-table model: a ZMP-constrained quadratic program.

Decision variables: the CoM jerk of both horizontal axes on the planning grid over the
moving span of the gait (every phase but the first and the last, where the robot stands).
Hard constraints: the ZMP lies inside the support polygon, shrunk by the margin, at every
planning knot *and* every control-clock sample (so the plan's ZMP — not only the LIPM's
knots — respects the sole, docs/paper-readings.md §16); the CoM starts and ends at rest. Cost: ZMP
tracking of the support centres plus a small jerk regulariser. Posed sparse (the CoM state
at each knot is a variable too, :func:`plan_com`) and solved by
:mod:`rh2_sim.planning.sparse_qp`. A whole-horizon problem (not a receding-horizon
preview) fits an acyclic step or walk: it starts and ends standing; 40 steps plan in
seconds.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from rh2_sim.planning.contact_schedule import ContactSchedule
from rh2_sim.planning.infeasible import InfeasiblePlanError
from rh2_sim.planning.lipm import STANDARD_GRAVITY_M_PER_S2, JerkBasis
from rh2_sim.planning.scenario import ComSpec
from rh2_sim.planning.sparse_qp import QPInfeasibleError, solve_sparse_qp

__all__ = ["ComPlan", "plan_com", "ZMP_WEIGHT", "JERK_WEIGHT"]

ZMP_WEIGHT = 1.0
"""Weight of the ZMP-tracking cost [1/m²]."""
JERK_WEIGHT = 1e-4
"""Weight of the jerk regulariser [s⁶/m²]: 1e-6 let the ZMP chatter and jump 27 mm per
control step; 1e-4 halves the peak CoM jerk (31 m/s³) and keeps ZMP steps below 6 mm."""
_PLACO_REGULARIZATION = 1e-8
"""Added to the jerk weight [s⁶/m²]: the regularisation of placo's QP (``Problem``), which
solved this problem (condensed on the jerks, dense) before; kept so the plans stay the
same."""


@dataclass(frozen=True)
class ComPlan:
    """Planned horizontal CoM motion (constant height ``height_m``).

    ``start_xy_m``/``end_xy_m`` [m] rest positions; ``jerk_m_per_s3`` shape (n_knot, 2).
    """

    basis: JerkBasis
    start_xy_m: np.ndarray
    jerk_m_per_s3: np.ndarray
    height_m: float
    gravity_m_per_s2: float = STANDARD_GRAVITY_M_PER_S2

    def __post_init__(self) -> None:
        for name in ("start_xy_m", "jerk_m_per_s3"):
            v = np.array(getattr(self, name), dtype=float)
            v.setflags(write=False)
            object.__setattr__(self, name, v)

    def evaluate(self, t_s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """CoM position [m], velocity [m/s], acceleration [m/s²], each (n, 3)."""
        p, v, a = self.basis.evaluate(self.jerk_m_per_s3, t_s)
        n = p.shape[0]
        pos = np.column_stack([self.start_xy_m + p, np.full(n, self.height_m)])
        vel = np.column_stack([v, np.zeros(n)])
        acc = np.column_stack([a, np.zeros(n)])
        return pos, vel, acc

    def zmp_m(self, t_s: np.ndarray) -> np.ndarray:
        """Cart-table ZMP ``c − (h/g) c̈`` [m], shape (n, 2)."""
        pos, _, acc = self.evaluate(t_s)
        return pos[:, :2] - (self.height_m / self.gravity_m_per_s2) * acc[:, :2]


def _constraint_times(basis: JerkBasis, control_times_s: np.ndarray) -> np.ndarray:
    knots = basis.t0_s + basis.dt_s * np.arange(basis.n_knot + 1)
    ctrl = np.asarray(control_times_s, dtype=float)
    ctrl = ctrl[(ctrl >= basis.t0_s) & (ctrl <= basis.t_end_s)]
    return np.unique(np.round(np.concatenate([knots, ctrl]), 12))


# Variables of the sparse problem, knot after knot (a banded KKT matrix): block j < n holds
# the CoM state (position, velocity, acceleration) of x then y at knot j and the two jerks
# on [t_j, t_j+1); the last block the state at knot n. Positions are relative to the start.
_BLOCK = 8


def _state_index(j: np.ndarray | int, axis: int, component: int) -> np.ndarray:
    return _BLOCK * np.asarray(j) + 3 * axis + component


def _jerk_index(j: np.ndarray | int, axis: int) -> np.ndarray:
    return _BLOCK * np.asarray(j) + 6 + axis


def _dynamics(n: int, dt: float) -> sp.csr_matrix:
    """Rows ``s_{j+1} − Φ s_j − Γ u_j = 0`` (exact integration of a constant jerk), then
    ``s_0 = 0``: shape (6 (n + 1), 8 n + 6)."""
    phi = np.array([[1.0, dt, dt**2 / 2], [0.0, 1.0, dt], [0.0, 0.0, 1.0]])
    gamma = np.array([dt**3 / 6, dt**2 / 2, dt])
    j = np.arange(n)
    rows, cols, vals = [], [], []
    for axis in range(2):
        for r in range(3):
            row = 6 * j + 3 * axis + r
            rows += [row]
            cols += [_state_index(j + 1, axis, r)]
            vals += [np.ones(n)]
            for c in range(3):
                if phi[r, c] != 0.0:
                    rows += [row]
                    cols += [_state_index(j, axis, c)]
                    vals += [np.full(n, -phi[r, c])]
            rows += [row]
            cols += [_jerk_index(j, axis)]
            vals += [np.full(n, -gamma[r])]
    init = 6 * n + np.arange(6)
    rows += [init]
    cols += [init % 6]  # block 0's states
    vals += [np.ones(6)]
    return sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                         shape=(6 * (n + 1), _BLOCK * n + 6))


def _zmp_rows(basis: JerkBasis, t_s: np.ndarray, h_over_g: float) -> tuple[sp.csr_matrix, ...]:
    """Per axis, the sparse rows mapping the variables to the ZMP (relative to the start)
    at ``t_s``: ``c_j + ċ_j τ + c̈_j τ²/2 + u_j τ³/6 − (h/g)(c̈_j + u_j τ)``, τ = t − t_j."""
    n, dt = basis.n_knot, basis.dt_s
    tt = np.clip(t_s, basis.t0_s, basis.t_end_s) - basis.t0_s
    j = np.clip(np.floor(tt / dt + 1e-9).astype(int), 0, n - 1)
    tau = np.clip(tt - j * dt, 0.0, dt)
    coeff = np.column_stack([np.ones_like(tau), tau, tau**2 / 2 - h_over_g,
                             tau**3 / 6 - h_over_g * tau])
    rows = np.repeat(np.arange(tau.size), 4)
    out = []
    for axis in range(2):
        cols = np.column_stack([_state_index(j, axis, 0), _state_index(j, axis, 1),
                                _state_index(j, axis, 2), _jerk_index(j, axis)]).ravel()
        out.append(sp.csr_matrix((coeff.ravel(), (rows, cols)),
                                 shape=(tau.size, _BLOCK * n + 6)))
    return tuple(out)


def plan_com(
    schedule: ContactSchedule,
    com: ComSpec,
    planning_dt_s: float,
    control_times_s: np.ndarray,
    gravity_m_per_s2: float = STANDARD_GRAVITY_M_PER_S2,
    zmp_offset_m: np.ndarray | None = None,
) -> ComPlan:
    """Solve the ZMP QP for ``schedule``'s gait; raise if no plan keeps the margin.

    ``com``: CoM height and ZMP margin; ``planning_dt_s``: the jerk grid [s];
    ``control_times_s``: the control-clock samples [s] the ZMP constraint also holds at;
    ``gravity_m_per_s2``: use the dynamics model's value so both ZMPs agree. The horizon
    is the gait's moving span (the robot stands before and after it).

    ``zmp_offset_m`` (default none), shape (len(control_times_s), 2) [m]: a known offset
    Δ(t) of the ZMP the robot will actually produce from the cart-table one (the swing
    leg's momentum, :mod:`rh2_sim.planning.multibody_zmp`), linear between the control
    samples. The margin then holds for, and the tracking cost pulls, ``c − (h/g) c̈ + Δ``.

    The problem (cost and constraints above) is posed over the CoM states at the knots
    and the jerks, linked by the exact integration of each constant jerk: every matrix is
    sparse and banded in time, and :func:`~rh2_sim.planning.sparse_qp.solve_sparse_qp`
    solves it in time linear in the horizon. Its optimum is the condensed (jerk-only)
    problem's: the same cost, the same constraints.
    """
    t0, t1 = schedule.gait.moving_span_s
    n = int(round((t1 - t0) / planning_dt_s))
    basis = JerkBasis(t0_s=t0, dt_s=planning_dt_s, n_knot=n)
    start = schedule.zmp_reference_m(np.array([t0]))[0]
    end = schedule.zmp_reference_m(np.array([t1]))[0]
    h_over_g = com.height_m / gravity_m_per_s2

    t = _constraint_times(basis, control_times_s)
    zmp_x, zmp_y = _zmp_rows(basis, t, h_over_g)
    n_var = _BLOCK * n + 6
    offset = np.zeros((t.size, 2))
    if zmp_offset_m is not None:
        ctrl = np.asarray(control_times_s, dtype=float)
        offset = np.column_stack([np.interp(t, ctrl, zmp_offset_m[:, i]) for i in range(2)])

    polygons = schedule.polygons()
    phases = schedule.phase_index(t)
    rows_g, rows_h = [], []
    for k in np.unique(phases):
        normals, offsets = polygons[k].halfplanes()
        sel = phases == k
        for nrm, off in zip(normals, offsets, strict=True):
            rows_g.append(nrm[0] * zmp_x[sel] + nrm[1] * zmp_y[sel])
            rows_h.append(off - com.zmp_margin_m - nrm @ start - offset[sel] @ nrm)

    last = np.array([_state_index(n, axis, c) for axis in range(2) for c in range(3)])
    terminal = sp.csr_matrix((np.ones(6), (np.arange(6), last)), shape=(6, n_var))
    eq = sp.vstack([_dynamics(n, planning_dt_s), terminal], format="csr")
    eq_rhs = np.concatenate([np.zeros(6 * (n + 1)),
                             [end[0] - start[0], 0.0, 0.0, end[1] - start[1], 0.0, 0.0]])

    target = schedule.zmp_reference_m(t) - start - offset
    jerks = np.concatenate([_jerk_index(np.arange(n), 0), _jerk_index(np.arange(n), 1)])
    regulariser = np.zeros(n_var)
    regulariser[jerks] = JERK_WEIGHT + _PLACO_REGULARIZATION
    hessian = 2.0 * (ZMP_WEIGHT * (zmp_x.T @ zmp_x + zmp_y.T @ zmp_y) + sp.diags(regulariser))
    gradient = -2.0 * ZMP_WEIGHT * (zmp_x.T @ target[:, 0] + zmp_y.T @ target[:, 1])
    try:
        z = solve_sparse_qp(hessian, gradient, eq, eq_rhs, sp.vstack(rows_g, format="csr"),
                            np.concatenate(rows_h))
    except QPInfeasibleError as exc:
        raise InfeasiblePlanError(
            f"no CoM plan keeps the ZMP {com.zmp_margin_m:g} m inside the support polygon "
            f"(com.height_m = {com.height_m:g} m); lengthen the double-support phases or "
            f"reduce com.zmp_margin_m ({exc})"
        ) from exc
    jerk = np.column_stack([z[_jerk_index(np.arange(n), 0)], z[_jerk_index(np.arange(n), 1)]])
    return ComPlan(
        basis=basis,
        start_xy_m=start,
        jerk_m_per_s3=jerk,
        height_m=com.height_m,
        gravity_m_per_s2=gravity_m_per_s2,
    )
