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


def _shade_phases(ax, plan: GaitPlan) -> None:
    """Shade each phase of ``plan`` on ``ax`` and name it along the top."""
    bands = {}
    for i, name in enumerate(plan.phase_names):
        sel = plan.time_s[plan.phase == i]
        if name in _PHASE_COLOURS and sel.size:
            ax.axvspan(sel[0], sel[-1], color=_PHASE_COLOURS[name], lw=0)
            bands[name] = (sel[0], sel[-1])
    label_bands(ax, bands)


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
    labels = {
        "pre_roll": ("both soles, before the step", "tab:blue"),
        "single_support": ("stance sole", "tab:orange"),
        "final_double_support": ("both soles, after the step", "tab:purple"),
    }
    for k in np.unique(plan.phase):
        name = plan.phase_names[k]
        if name not in labels:
            continue
        poly = plan.support_polygon_m(int(np.flatnonzero(plan.phase == k)[0]))
        closed = np.vstack([poly, poly[:1]])
        text, colour = labels[name]
        ax.plot(closed[:, 0], closed[:, 1], lw=1.2, color=colour, label=f"support: {text}")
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
    fig.suptitle(
        f"{plan.metadata.get('scenario', '')}: {plan.metadata.get('swing_leg')} leg swings "
        f"{plan.metadata.get('stride_m')} m, apex {plan.metadata.get('lift_height_m')} m"
    )
    return fig
