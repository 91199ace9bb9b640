"""PNG figures of a walk: paper Fig. 8 (joint tracking and loads) and Fig. 9 (swing foot)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib import colormaps
from matplotlib.cm import ScalarMappable
from matplotlib.colors import Normalize

from rh2_sim.plotting import label_bands, new_figure
from rh2_sim.walk.falls import FallReport, detect_fall
from rh2_sim.walk.metrics import foot_error_m, foot_reference_m
from rh2_sim.walk.phases import stance_masks, swing_foot
from rh2_sim.walk.run import WalkResult

__all__ = ["plot_fig8", "plot_fig9", "fig8_figure", "fig9_figure", "FIG8_JOINTS",
           "FOOT_COLORS", "FALL_COLOR", "shade_supports", "save_figure", "fall_report",
           "fall_label"]

FIG8_JOINTS = ("knee", "ankle_roll", "ankle_pitch")
"""The paper's Fig. 8 joints (of the swing leg)."""
_PHASE_COLORS = {"settle": "#eeeeee", "pre_roll": "#f4f4f4", "maneuver": "#e3f0fb",
                 "final_double_support": "#fbf1e0", "post_roll": "#f4f4f4"}
_OTHER_PHASE_COLOR = "#f4f4f4"
FOOT_COLORS = {"left": "tab:blue", "right": "tab:red"}
"""Colour of each foot's footholds and soles in the walk's figures."""
_STANCE_COLORS = {"left": "#dce9f7", "right": "#fbe3d6"}
"""Shading of a single support, by stance foot (the other foot swings)."""
_DOUBLE_COLOR = "#eeeeee"
FALL_COLOR = "crimson"
"""Colour of the fall marker in the walk's figures."""


def fall_report(result: WalkResult) -> FallReport:
    """The walk's fall check, the one its summary makes (default criteria)."""
    stance = stance_masks(result.plan.gait, result.plan.phase[result.plan_index])
    return detect_fall(result.time_s, result.bodies, stance)


def fall_label(fall: FallReport) -> str:
    """A fall marker's legend: when, which body, what."""
    return f"fall detected, t = {fall.time_s:.3f} s ({fall.body} {fall.quantity})"


def _shade(ax, result: WalkResult, named: bool = False) -> None:
    """Shade the phases of the walk on ``ax`` and mark every lift-off; ``named``: also name
    the phases along its top."""
    windows = result.phase_windows_s
    for name, (a, b) in windows.items():
        ax.axvspan(a, b, color=_PHASE_COLORS.get(name, _OTHER_PHASE_COLOR), zorder=0, lw=0)
    for k, step in enumerate(result.plan.gait.footsteps):
        ax.axvline(result.config.settle_s + step.lift_off_s, color="0.5", lw=0.6, ls=":",
                   label="swing foot lift-off" if k == 0 else None, zorder=0.5)
    if named:
        label_bands(ax, windows)


def shade_supports(ax, result: WalkResult, named: bool = False) -> None:
    """Shade every support phase of the walk's gait on ``ax`` (simulation time): the settle
    and double supports grey, each single support by its stance foot; ``named``: also
    number the footsteps along its top (``3L``: footstep 3, the left foot swings)."""
    o = result.config.settle_s
    ax.axvspan(0.0, o, color=_PHASE_COLORS["settle"], zorder=0, lw=0)
    bands = {"settle": (0.0, o)}
    for p in result.plan.gait.phases:
        if p.kind == "single_support":
            assert p.stance_foot is not None and p.swing_foot is not None
            ax.axvspan(o + p.start_s, o + p.stop_s, color=_STANCE_COLORS[p.stance_foot],
                       zorder=0, lw=0, label=f"single support on the {p.stance_foot} foot")
            bands[f"{p.step_index + 1}{p.swing_foot[0].upper()}"] = (o + p.start_s,
                                                                     o + p.stop_s)
        else:
            ax.axvspan(o + p.start_s, o + p.stop_s, color=_DOUBLE_COLOR, zorder=0, lw=0,
                       label="double support")
    if named:
        label_bands(ax, bands)


def _figure_legend(fig, axes) -> None:
    """One legend below every axes, each label once (the lift-off marker last)."""
    seen: dict = {}
    for ax in axes:
        for h, lab in zip(*ax.get_legend_handles_labels(), strict=True):
            seen.setdefault(lab, h)
    labels = sorted(seen, key=lambda lab: lab == "swing foot lift-off")
    fig.legend([seen[lab] for lab in labels], labels, loc="outside lower center",
               ncol=min(4, len(labels)), fontsize=8)


def save_figure(fig, path: str | Path) -> Path:
    """Write ``fig`` as PNG (110 dpi) at ``path`` and return it."""
    fig.savefig(path, dpi=110)
    return Path(path)


def plot_fig8(result: WalkResult, path: str | Path) -> Path:
    """Write :func:`fig8_figure` as PNG at ``path``."""
    return save_figure(fig8_figure(result), path)


def fig8_figure(result: WalkResult):
    """Knee, ankle roll, ankle pitch: θ_d and θ_l [deg], error [deg] and load (spring
    torque) [N·m] over the whole walk (a matplotlib Figure, not managed by pyplot).

    One footstep (the paper's step): the swing leg's three joints, the walk's phase windows
    shaded and named (the paper's Fig. 8). More footsteps: both legs' (every leg that
    steps), each support phase shaded (single supports by stance foot) and every footstep
    numbered along the top, a lift-off marker per footstep."""
    gait = result.plan.gait
    walk = len(gait.footsteps) > 1
    sides = gait.stepping_feet if walk else (swing_foot(gait),)
    rows = [(side, jt) for side in sides for jt in FIG8_JOINTS]
    t = result.time_s
    rec = result.joints
    size = (float(np.clip(4.0 + 1.0 * t[-1], 12.0, 20.0)), 3.0 * len(rows) + 1.0) if walk \
        else (12, 9.5)
    fig = new_figure(figsize=size, layout="constrained")
    axes = np.atleast_2d(fig.subplots(len(rows), 2, sharex=True))
    twins = []
    fall = fall_report(result) if walk else None
    for row, (side, jt) in enumerate(rows):
        j = result.legs.joint_names.index(f"{side}_{jt}")
        a, b = axes[row]
        for ax in (a, b):
            if walk:
                shade_supports(ax, result, named=row == 0)
                _lift_offs(ax, result)
                if fall is not None and fall.fell:
                    ax.axvline(fall.time_s, color=FALL_COLOR, lw=1.5, label=fall_label(fall))
            else:
                _shade(ax, result, named=row == 0)
        a.plot(t, np.degrees(rec.reference_rad[:, 0, j]), "k--", lw=1.2, label="reference θ_d")
        a.plot(t, np.degrees(rec.link_rad[:, 0, j]), "C0", lw=1.0, label="actual θ_l")
        a.set_ylabel(f"{side} {jt.replace('_', ' ')} [deg]")
        b.plot(t, np.degrees(rec.error_rad[:, 0, j]), "C3", lw=1.0, label="error θ_d − θ_l")
        b.set_ylabel("error [deg]", color="C3")
        b.axhline(0, color="0.6", lw=0.5)
        load = b.twinx()
        load.plot(t, rec.spring_torque_nm[:, 0, j], "C2", lw=0.9, label="load (joint torque)")
        load.set_ylabel("load [N·m]", color="C2")
        twins.append(load)
    for ax in axes[-1]:
        ax.set_xlabel("time [s]")
    _figure_legend(fig, [*axes[0], twins[0]])
    legs = "both legs'" if len(sides) == 2 else f"{sides[0]} leg's"
    what = (f"{legs} knee and ankle tracking and loads, {len(gait.footsteps)} footsteps"
            if walk else "swing-leg knee and ankle tracking and loads")
    fig.suptitle(f"Fig. 8 — {result.config.scenario.name}, {result.config.controller}: {what}")
    return fig


def _lift_offs(ax, result: WalkResult) -> None:
    """A dotted line at every footstep's lift-off, in its foot's colour."""
    for step in result.plan.gait.footsteps:
        ax.axvline(result.config.settle_s + step.lift_off_s, color=FOOT_COLORS[step.foot],
                   lw=0.6, ls=":", zorder=0.5, label=f"{step.foot} foot lift-off")


_CHAIN = ("hip_yaw", "hip_pitch", "knee", "ankle_pitch")
"""Joints whose moving bodies draw a leg (hip, thigh, shank, ankle), for any robot."""


def _side_view(ax, result: WalkResult) -> None:
    names = result.bodies.body_names
    model = result.legs.model
    pos = result.bodies.body_position_m
    trunk = names.index("trunk")
    o, gait = result.config.settle_s, result.plan.gait
    times = np.arange(o, o + gait.moving_span_s[1] + 1e-9, 0.1)  # plan start to standing
    cmap = colormaps["viridis"]
    for n, ts in enumerate(times):
        k = int(np.argmin(np.abs(result.time_s - ts)))
        color = cmap(n / max(len(times) - 1, 1))
        for side, ls in (("left", "-"), ("right", "--")):
            bodies = [model.joint(f"{side}_{j}").bodyid.item() for j in _CHAIN]
            idx = [trunk] + [names.index(model.body(b).name) for b in bodies]
            pts = np.vstack([pos[k, idx], result.bodies.sole_m(side)[k]])
            ax.plot(pts[:, 0], pts[:, 2], ls, color=color, lw=1.0)
        ax.plot(*result.bodies.com_m[k, [0, 2]], "o", color=color, ms=3)
    ref = result.plan.com_m[result.plan_index]
    ax.plot(ref[:, 0], ref[:, 2], "k:", lw=0.8, label="planned CoM")
    ax.axhline(0.0, color="0.3", lw=1.0)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("z [m]")
    ax.set_title("(d) side view every 0.1 s (solid: left leg, dashed: right; dots: CoM)",
                 fontsize=10)
    sm = ScalarMappable(cmap=cmap, norm=Normalize(times[0], times[-1]))
    ax.figure.colorbar(sm, ax=ax, label="time [s] (colour of each pose)", shrink=0.8)


def plot_fig9(result: WalkResult, path: str | Path) -> Path:
    """Write :func:`fig9_figure` as PNG at ``path``."""
    return save_figure(fig9_figure(result), path)


def fig9_figure(result: WalkResult):
    """Swing sole x and z against the plan [m], its error (x, y, z) [mm] and a side-view
    schematic of the robot's evolution, colour = time (a matplotlib Figure; not managed
    by pyplot)."""
    side = swing_foot(result.plan.gait)
    t = result.time_s
    act = result.bodies.sole_m(side)
    ref = foot_reference_m(result, side)
    err = foot_error_m(result, side)
    fig = new_figure(figsize=(13, 9.5), layout="constrained")
    grid = fig.add_gridspec(3, 2, width_ratios=(1.0, 1.1))
    series = []
    labels = (("(a)", 0, "x"), ("(b)", 2, "z"))
    for row, (tag, i, axis) in enumerate(labels):
        ax = fig.add_subplot(grid[row, 0])
        _shade(ax, result, named=True)
        ax.plot(t, ref[:, i], "k--", lw=1.2, label="reference")
        ax.plot(t, act[:, i], "C0", lw=1.0, label="actual")
        ax.set_ylabel(f"{side} sole {axis} [m]")
        ax.set_title(f"{tag} swing sole {axis} (world)", fontsize=10)
        series.append(ax)
    ax = fig.add_subplot(grid[2, 0])
    series.append(ax)
    _shade(ax, result, named=True)
    for i, axis in enumerate("xyz"):
        ax.plot(t, 1e3 * err[:, i], f"C{i + 1}", lw=1.0, label=f"error {axis}")
    ax.axhline(0, color="0.6", lw=0.5)
    ax.set_ylabel("error [mm]")
    ax.set_xlabel("time [s]")
    ax.set_title("(c) swing sole error, actual − reference (soft contact sinks ≈ 0.75 mm)",
                 fontsize=10)
    side_view = fig.add_subplot(grid[:, 1])
    _side_view(side_view, result)
    _figure_legend(fig, [*series, side_view])
    fig.suptitle(f"Fig. 9 — {result.config.scenario.name}, {result.config.controller}: "
                 f"{side} foot trajectory and robot evolution")
    return fig
