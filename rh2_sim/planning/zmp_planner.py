"""CoM planning with the cart-table model: a ZMP-constrained quadratic program.

Decision variables: the CoM jerk of both horizontal axes on the planning grid over the
moving span of the gait (every phase but the first and the last, where the robot stands).
Hard constraints: the ZMP lies inside the support polygon, shrunk by the margin, at every
planning knot *and* every control-clock sample (so the plan's ZMP — not only the LIPM's
knots — respects the sole, docs/paper-readings.md §16); the CoM starts and ends at rest. Cost: ZMP
tracking of the support centres plus a small jerk regulariser. Solved with placo's QP
(``placo.Problem``). A whole-step problem (not a receding-horizon preview) fits an acyclic
half step: it starts and ends standing.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import placo

from rh2_sim.planning.contact_schedule import ContactSchedule
from rh2_sim.planning.infeasible import InfeasiblePlanError
from rh2_sim.planning.lipm import STANDARD_GRAVITY_M_PER_S2, JerkBasis
from rh2_sim.planning.scenario import ComSpec

__all__ = ["ComPlan", "plan_com", "ZMP_WEIGHT", "JERK_WEIGHT"]

ZMP_WEIGHT = 1.0
"""Weight of the ZMP-tracking cost [1/m²]."""
JERK_WEIGHT = 1e-4
"""Weight of the jerk regulariser [s⁶/m²]: 1e-6 let the ZMP chatter and jump 27 mm per
control step; 1e-4 halves the peak CoM jerk (31 m/s³) and keeps ZMP steps below 6 mm."""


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
        p, v, a = self.basis.matrices(t_s)
        n = p.shape[0]
        pos = np.column_stack([self.start_xy_m + p @ self.jerk_m_per_s3, np.full(n, self.height_m)])
        vel = np.column_stack([v @ self.jerk_m_per_s3, np.zeros(n)])
        acc = np.column_stack([a @ self.jerk_m_per_s3, np.zeros(n)])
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
    """
    t0, t1 = schedule.gait.moving_span_s
    n = int(round((t1 - t0) / planning_dt_s))
    basis = JerkBasis(t0_s=t0, dt_s=planning_dt_s, n_knot=n)
    ref = schedule.zmp_reference_m(np.array([t0]))
    start = ref[0]
    end = schedule.zmp_reference_m(np.array([t1]))[0]
    h_over_g = com.height_m / gravity_m_per_s2

    t = _constraint_times(basis, control_times_s)
    p_mat, v_mat, a_mat = basis.matrices(t)
    zmp_mat = p_mat - h_over_g * a_mat  # p = start + zmp_mat @ u, per axis
    zero = np.zeros_like(zmp_mat)
    zmp_x = np.hstack([zmp_mat, zero])
    zmp_y = np.hstack([zero, zmp_mat])
    offset = np.zeros((t.size, 2))
    if zmp_offset_m is not None:
        ctrl = np.asarray(control_times_s, dtype=float)
        offset = np.column_stack([np.interp(t, ctrl, zmp_offset_m[:, i]) for i in range(2)])

    problem = placo.Problem()
    u = problem.add_variable(2 * n)

    def affine(a: np.ndarray, b: np.ndarray) -> placo.Expression:
        e = u.expr()
        e.A = np.ascontiguousarray(a)
        e.b = np.ascontiguousarray(b, dtype=float)
        return e

    polygons = schedule.polygons()
    phases = schedule.phase_index(t)
    rows_a, rows_b = [], []
    for k in np.unique(phases):
        normals, offsets = polygons[k].halfplanes()
        sel = phases == k
        for nrm, off in zip(normals, offsets, strict=True):
            rows_a.append(nrm[0] * zmp_x[sel] + nrm[1] * zmp_y[sel])
            rows_b.append(nrm @ start - off + com.zmp_margin_m + offset[sel] @ nrm)
    problem.add_constraint(affine(np.vstack(rows_a), np.concatenate(rows_b)) <= 0.0).configure(
        "hard", 1.0
    )

    end_rows = np.vstack([p_mat[-1:], v_mat[-1:], a_mat[-1:]])
    z3 = np.zeros_like(end_rows)
    terminal = np.vstack([np.hstack([end_rows, z3]), np.hstack([z3, end_rows])])
    goal = np.concatenate([[end[0] - start[0], 0.0, 0.0], [end[1] - start[1], 0.0, 0.0]])
    problem.add_constraint(affine(terminal, -goal) == 0.0).configure("hard", 1.0)

    target = schedule.zmp_reference_m(t) - start - offset
    track = affine(np.vstack([zmp_x, zmp_y]), -np.concatenate([target[:, 0], target[:, 1]]))
    problem.add_constraint(track == 0.0).configure("soft", ZMP_WEIGHT)
    problem.add_constraint(affine(np.eye(2 * n), np.zeros(2 * n)) == 0.0).configure(
        "soft", JERK_WEIGHT
    )
    try:
        problem.solve()
    except RuntimeError as exc:
        raise InfeasiblePlanError(
            f"no CoM plan keeps the ZMP {com.zmp_margin_m:g} m inside the support polygon "
            f"(com.height_m = {com.height_m:g} m); lengthen the double-support phases or "
            f"reduce com.zmp_margin_m ({exc})"
        ) from exc
    jerk = np.asarray(u.value).reshape(2, n).T
    return ComPlan(
        basis=basis,
        start_xy_m=start,
        jerk_m_per_s3=jerk,
        height_m=com.height_m,
        gravity_m_per_s2=gravity_m_per_s2,
    )
