"""PNG figures of a walk's balance: the footsteps from above (planned vs landed footholds,
CoM and ZMP planned vs measured) and the ZMP–DCM–CoM time figure (sagittal x, lateral y).

Planned: the plan's (``plan.npz``). Measured ZMP: the feet's F/T readings
(:func:`rh2_sim.walk.zmp.measured_zmp_m`). Landed footholds, the simulated CoM and DCM:
MuJoCo's state in the bodies recording (:mod:`rh2_sim.walk.landings`,
:mod:`rh2_sim.walk.dcm`), a measurement of the walk no controller reads.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from rh2_sim.planning.support import sole_corners
from rh2_sim.plotting import legend_beside, new_figure
from rh2_sim.walk.dcm import planned_dcm_m, simulated_dcm_m, walk_omega_rad_per_s
from rh2_sim.walk.figures import FALL_COLOR as _FALL
from rh2_sim.walk.figures import FOOT_COLORS, fall_label, fall_report, save_figure, shade_supports
from rh2_sim.walk.landings import step_landings
from rh2_sim.walk.run import WalkResult
from rh2_sim.walk.zmp import measured_zmp_m

__all__ = ["plot_footsteps", "footsteps_figure", "plot_balance", "balance_figure"]

_PLANNED = dict(ls="--", lw=1.2)
_ZMP, _COM, _DCM = "tab:green", "k", "tab:purple"



def _sole(ax, result: WalkResult, xy, yaw_rad: float, color, **kw):
    robot = result.config.scenario.robot
    c = sole_corners(np.asarray(xy, dtype=float), robot.sole_length_m, robot.sole_width_m,
                     yaw_rad)
    c = np.vstack([c, c[:1]])
    return ax.plot(c[:, 0], c[:, 1], color=color, **kw)


def plot_footsteps(result: WalkResult, path: str | Path) -> Path:
    """Write :func:`footsteps_figure` as PNG at ``path``."""
    return save_figure(footsteps_figure(result), path)


def footsteps_figure(result: WalkResult):
    """From above, x–y [m] in the world: the initial and planned footholds (sole rectangles
    at their yaw, dashed, numbered in order) against the landed ones (solid: the sole frame
    0.1 s after touchdown, :func:`~rh2_sim.walk.landings.step_landings`), planned CoM and
    ZMP against the simulated CoM and the measured ZMP (grey after a fall, the CoM there
    marked ×); below, each footstep's landing error [mm] and |yaw error| [deg] (a
    matplotlib Figure, not managed by pyplot)."""
    gait, plan = result.plan.gait, result.plan
    landings = step_landings(result)
    after = result.time_s >= result.config.settle_s  # the plan's part of the walk
    com = result.bodies.com_m[after, :2]
    fall = fall_report(result)
    standing = after if not fall.fell else after & (result.time_s <= fall.time_s)
    measured = measured_zmp_m(result)
    zmp, fallen = measured[standing], measured[after & ~standing]
    holds = [h.position_m[:2] for h in gait.initial_footholds]
    holds += [s.position_m[:2] for s in gait.footsteps]
    pts = np.vstack([plan.com_m[:, :2], plan.zmp_m, com, np.array(holds)])
    pts = pts[np.isfinite(pts).all(axis=1)]
    span = np.ptp(pts, axis=0) + 0.35
    width = 13.0
    height = float(np.clip(0.62 * width * span[1] / span[0], 2.5, 9.0)) + 3.2  # beside: legend
    fig = new_figure(figsize=(width, height), layout="constrained")
    top, bottom = fig.subplots(2, 1, height_ratios=(height - 3.2, 2.6))
    for hold in gait.initial_footholds:
        _sole(top, result, hold.position_m, hold.yaw_rad, "0.45", lw=1.0,
              label="initial foothold")
    for k, (step, land) in enumerate(zip(gait.footsteps, landings, strict=True)):
        color = FOOT_COLORS[step.foot]
        _sole(top, result, step.position_m, step.yaw_rad, color, **_PLANNED,
              label=f"planned foothold, {step.foot} foot")
        top.annotate(f"{k + 1}", step.position_m[:2], color=color, fontsize=11,
                     fontweight="bold", ha="center", va="center")
        if land["landed_position_m"] is not None:
            _sole(top, result, land["landed_position_m"], math.radians(land["landed_yaw_deg"]),
                  color, lw=1.0, label=f"landed foothold, {step.foot} foot")
    top.plot(plan.com_m[:, 0], plan.com_m[:, 1], color=_COM, **_PLANNED, label="planned CoM")
    top.plot(com[:, 0], com[:, 1], color=_COM, lw=1.0, label="simulated CoM (MuJoCo)")
    top.plot(plan.zmp_m[:, 0], plan.zmp_m[:, 1], color=_ZMP, **_PLANNED, label="planned ZMP")
    top.plot(zmp[:, 0], zmp[:, 1], color=_ZMP, lw=0.5, alpha=0.6,
             label="measured ZMP (ankle F/T)" + (" until the fall" if fall.fell else ""))
    if fall.fell and fall.time_s is not None:
        top.plot(fallen[:, 0], fallen[:, 1], color="0.55", lw=0.4, alpha=0.6,
                 label="measured ZMP (ankle F/T) after the fall")
        k = int(np.searchsorted(result.time_s, fall.time_s))
        top.plot(*result.bodies.com_m[k, :2], "x", color=_FALL, ms=12, mew=2.5,
                 label=f"simulated CoM at the fall, t = {fall.time_s:.3f} s")
    top.set(xlabel="x [m]", ylabel="y [m]",
            title="footholds from above: planned (dashed, numbered) vs landed (solid)")
    top.set_aspect("equal", adjustable="box")
    top.grid(alpha=0.3)
    _dedup_legend(top)

    errors = [np.nan if s["landing_error_m"] is None else 1e3 * s["landing_error_m"]
              for s in landings]
    yaw_err = [np.nan if s["landing_yaw_error_deg"] is None else s["landing_yaw_error_deg"]
               for s in landings]
    n = np.arange(1, len(landings) + 1)
    bottom.bar(n - 0.2, errors, 0.4, color=[FOOT_COLORS[s["foot"]] for s in landings],
               label="landing error |landed − planned| (x, y)")
    bottom.set(xlabel="footstep", ylabel="landing error [mm]")
    bottom.set_xticks(n if n.size else [0])
    bottom.set_xlim(0.3, max(len(landings), 1) + 0.7)
    yaw = bottom.twinx()
    yaw.bar(n + 0.2, np.abs(yaw_err), 0.4, color="0.6", label="|landed − planned yaw|")
    yaw.set_ylabel("yaw error [deg]")
    h1, l1 = bottom.get_legend_handles_labels()
    h2, l2 = yaw.get_legend_handles_labels()
    legend_beside(yaw, h1 + h2, l1 + l2, bbox_to_anchor=(1.08, 1.0))
    n_steps = len(gait.footsteps)
    fig.suptitle(f"Footsteps — {result.config.scenario.name}, {result.config.controller}: "
                 f"{n_steps} footstep{'s' * (n_steps != 1)}"
                 + (f"; {fall_label(fall)}" if fall.fell else ""))
    return fig


def _dedup_legend(ax) -> None:
    seen: dict = {}
    for h, lab in zip(*ax.get_legend_handles_labels(), strict=True):
        seen.setdefault(lab, h)
    legend_beside(ax, list(seen.values()), list(seen))


def plot_balance(result: WalkResult, path: str | Path) -> Path:
    """Write :func:`balance_figure` as PNG at ``path``."""
    return save_figure(balance_figure(result), path)


def balance_figure(result: WalkResult):
    """Sagittal (x) and lateral (y) [m] against time [s]: planned ZMP, CoM and DCM
    ξ = c + ċ/ω (ω = √(g/z_c)), the measured ZMP (ankle F/T) and the simulated CoM and DCM
    (MuJoCo's state), support phases shaded (single supports by stance foot, footsteps
    numbered) (a matplotlib Figure, not managed by pyplot)."""
    plan = result.plan
    t = result.time_s
    o = result.config.settle_s
    omega = walk_omega_rad_per_s(result)
    tp = plan.time_s + o
    zmp = measured_zmp_m(result)
    dcm_plan = planned_dcm_m(plan, omega)
    dcm_sim = simulated_dcm_m(result)
    com = result.bodies.com_m
    fall = fall_report(result)
    width = float(np.clip(2.0 + 1.1 * t[-1], 12.0, 22.0)) if t.size else 12.0
    fig = new_figure(figsize=(width, 8.5), layout="constrained")
    axes = fig.subplots(2, 1, sharex=True)
    for i, (ax, axis) in enumerate(zip(axes, ("x (sagittal)", "y (lateral)"), strict=True)):
        shade_supports(ax, result, named=True)
        ax.plot(tp, plan.zmp_m[:, i], color=_ZMP, **_PLANNED, label="planned ZMP")
        ax.plot(t, zmp[:, i], color=_ZMP, lw=0.6, alpha=0.7, label="measured ZMP (ankle F/T)")
        ax.plot(tp, plan.com_m[:, i], color=_COM, **_PLANNED, label="planned CoM")
        ax.plot(t, com[:, i], color=_COM, lw=1.0, label="simulated CoM (MuJoCo)")
        ax.plot(tp, dcm_plan[:, i], color=_DCM, **_PLANNED, label="planned DCM ξ = c + ċ/ω")
        ax.plot(t, dcm_sim[:, i], color=_DCM, lw=1.0, label="simulated DCM (MuJoCo)")
        if fall.fell:
            ax.axvline(fall.time_s, color=_FALL, lw=1.5, label=fall_label(fall))
        ax.set_ylabel(f"{axis} [m]")
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel("time [s] (simulation; the plan starts after the settle)")
    _dedup_legend(axes[0])
    fig.suptitle(f"ZMP, DCM and CoM — {result.config.scenario.name}, "
                 f"{result.config.controller}: ω = √(g/z_c) = {omega:.3f} 1/s")
    return fig
