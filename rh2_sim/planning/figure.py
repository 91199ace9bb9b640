"""Overview figure of a plan: feet, CoM and ZMP against the supports, joint references."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from rh2_sim.planning.gait_plan import GaitPlan
from rh2_sim.plotting import label_bands, legend_beside, new_figure

__all__ = ["plot_plan", "plan_figure"]

_PHASE_COLOURS = {
    "pre_roll": "#eeeeee",
    "double_support": "#dde8f5",
    "single_support": "#f5e3d0",
    "final_double_support": "#c9dbef",
    "post_roll": "#eeeeee",
}
_KIND_COLOURS = {"double_support": "#dde8f5", "single_support": "#f5e3d0"}
"""Colour of a phase not named in ``_PHASE_COLOURS`` (e.g. step k's ``single_support_k``)."""


def _shade_phases(ax, plan: GaitPlan) -> None:
    """Shade each phase of ``plan``'s gait on ``ax`` and name it along the top."""
    bands = {}
    for i, phase in enumerate(plan.gait.phases):
        sel = plan.time_s[plan.phase == i]
        if sel.size:
            colour = _PHASE_COLOURS.get(phase.name, _KIND_COLOURS[phase.kind])
            ax.axvspan(sel[0], sel[-1], color=colour, lw=0)
            bands[phase.name] = (sel[0], sel[-1])
    label_bands(ax, bands)


def _support_label(plan: GaitPlan, phase: int) -> str:
    p = plan.gait.phases[phase]
    soles = "both soles" if p.kind == "double_support" else f"{p.stance_foot} sole"
    return f"support: {soles}, {p.name.replace('_', ' ')}"


def _title(plan: GaitPlan) -> str:
    """The scenario and its footsteps: foot, displacement from its last foothold, apex."""
    gait = plan.gait
    steps = []
    for s in gait.footsteps:
        before = gait.foothold(s.foot, s.lift_off_s).position_m
        dx, dy = (s.position_m[i] - before[i] for i in range(2))
        steps.append(f"{s.foot} foot {dx:+.2f} m x{f', {dy:+.2f} m y' if abs(dy) > 5e-3 else ''}"
                     f", apex {s.lift_height_m:g} m")
    return f"{plan.metadata.get('scenario', '')}: " + ("; ".join(steps) or "standing")


def plot_plan(plan: GaitPlan, path: str | Path) -> Path:
    """Write :func:`plan_figure` of ``plan`` as PNG to ``path`` and return it."""
    fig = plan_figure(plan)
    path = Path(path)
    fig.savefig(path, dpi=110)
    return path


def plan_figure(plan: GaitPlan):
    """Feet, CoM and ZMP [m] against time and the support polygons, and the joint
    references [deg], phases shaded and named (a matplotlib Figure, not managed by pyplot)."""
    t = plan.time_s
    fig = new_figure(figsize=(15, 9), layout="constrained")
    axes = fig.subplots(2, 2)
    ax = axes[0, 0]
    _shade_phases(ax, plan)
    for name, colour in (("left", "tab:blue"), ("right", "tab:red")):
        sole = getattr(plan, f"{name}_sole_m")
        ax.plot(t, sole[:, 0], color=colour, label=f"{name} sole x")
        ax.plot(t, sole[:, 2], color=colour, ls="--", label=f"{name} sole z")
    ax.plot(t, plan.com_m[:, 0], color="k", label="CoM x")
    ax.plot(t, plan.zmp_m[:, 0], color="tab:green", label="ZMP x")
    ax.set(xlabel="time [s]", ylabel="position [m]", title="Feet, CoM and ZMP (x, z) vs time")
    legend_beside(ax)
    ax.grid(alpha=0.3)

    ax = axes[0, 1]
    drawn: list[np.ndarray] = []
    for k in np.unique(plan.phase):  # each distinct support polygon once, first phase named
        poly = plan.support_polygon_m(int(np.flatnonzero(plan.phase == k)[0]))
        if any(p.shape == poly.shape and np.allclose(p, poly, atol=1e-9) for p in drawn):
            continue
        closed = np.vstack([poly, poly[:1]])
        ax.plot(closed[:, 0], closed[:, 1], lw=1.2, color=f"C{len(drawn) + 1}",
                label=_support_label(plan, int(k)))
        drawn.append(poly)
    ax.plot(plan.com_m[:, 0], plan.com_m[:, 1], "k", label="CoM")
    ax.plot(plan.zmp_m[:, 0], plan.zmp_m[:, 1], color="tab:green", label="ZMP (cart-table)")
    k = int(np.argmin(plan.zmp_margin_m))
    ax.plot(
        *plan.zmp_m[k],
        "o",
        color="tab:green",
        mfc="none",
        ms=10,
        label=f"smallest margin {1e3 * plan.zmp_margin_m[k]:.1f} mm",
    )
    ax.set(xlabel="x [m]", ylabel="y [m]", title="CoM and ZMP against the support polygons")
    ax.set_aspect("equal", adjustable="datalim")
    legend_beside(ax)
    ax.grid(alpha=0.3)

    for ax, leg in ((axes[1, 0], "left"), (axes[1, 1], "right")):
        _shade_phases(ax, plan)
        for j, name in enumerate(plan.joint_names):
            if name.startswith(leg):
                ax.plot(t, np.degrees(plan.q_rad[:, j]), label=name.removeprefix(f"{leg}_"))
        ax.set(xlabel="time [s]", ylabel="θ_d [deg]", title=f"{leg} leg joint references")
        legend_beside(ax)
        ax.grid(alpha=0.3)
    fig.suptitle(_title(plan))
    return fig
