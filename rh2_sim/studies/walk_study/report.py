"""The walk study's summary and figures.

- ``summary.json``'s per-controller block: ``walks``, ``failed`` (walks whose simulation
  raised: their ``error`` column says why), ``fell_fraction``, ``sub_degree_fraction`` (no
  fall and every ankle's max |error| < 1°), ``median_worst_ankle_deg``,
  ``p95_worst_ankle_deg`` (over the walks with a measured worst ankle);
- ``success.png``: the sub-degree fraction against each drawn parameter, binned (drive
  factors as their mean over the 12 joints);
- ``worst_ankle.png``: the worst-ankle histogram per controller;
- ``pairs.png``: per controller, the two drawn parameters with the largest |Spearman rank
  correlation| with the worst ankle error, one against the other, coloured by it.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pyarrow as pa
from scipy.stats import spearmanr

from rh2_sim.walk.legs import DRIVE_SCALES

__all__ = ["summarize", "parameter_columns", "plot_figures", "rank_effects", "results_units"]

SCALAR_PARAMETERS = ("T_sc", "T_ca", "encoder_noise_rad", "payload_kg", "payload_offset_x_m",
                     "payload_offset_y_m", "payload_offset_z_m", "floor_friction",
                     "push_force_n")


_UNITS = {
    "walk": ("index", "walk index (its draw: default_rng([seed, walk]))"),
    "controller": ("name", "joint controller on every joint"),
    "batch": ("index", "batch the walk ran in"),
    "noise_seed": ("seed", "encoder-noise seed of the walk"),
    "T_sc": ("s", "sensor-controller delay simulated (rounded to the physics step)"),
    "T_ca": ("s", "controller-actuator delay simulated (rounded to the physics step)"),
    "encoder_noise_rad": ("rad", "encoder noise sigma"),
    "payload_kg": ("kg", "payload welded to the trunk"),
    "payload_offset_x_m": ("m", "payload centre of mass, trunk frame x"),
    "payload_offset_y_m": ("m", "payload centre of mass, trunk frame y"),
    "payload_offset_z_m": ("m", "payload centre of mass, trunk frame z"),
    "floor_friction": ("1", "sole-floor sliding friction coefficient"),
    "push_force_n": ("N", "lateral (world y) push on the trunk, 0: none"),
    "push_start_s": ("s", "push start, simulation time (meaningless without a push)"),
    "fell": ("bool", "a fall criterion violated (rh2_sim.walk.falls)"),
    "fall_time_s": ("s", "time of the first violated fall criterion, NaN if none"),
    "fall_criterion": ("text", "the first violated fall criterion (body and quantity), empty "
                               "if none"),
    "diverged": ("bool", "a runaway or non-finite drive"),
    "worst_ankle_deg": ("deg", "largest ankle max |error| over the maneuver"),
    "worst_knee_deg": ("deg", "largest knee max |error| over the maneuver"),
    "sub_degree": ("bool", "did not fall and every ankle max |error| < 1 deg"),
    "max_landing_error_m": ("m", "largest footstep landing error (NaN: not all measured)"),
    "zmp_min_margin_m": ("m", "smallest measured ZMP margin in single support"),
    "zmp_inside_fraction": ("1", "fraction of single-support ticks with the ZMP inside"),
    "simulated_s": ("s", "simulated time recorded (a fallen walk stops)"),
    "error": ("text", "why the walk could not be simulated or measured, empty if it was"),
}
_PREFIX_UNITS = {
    "max_abs_error_deg": ("deg", "max |error| over the maneuver"),
    "rms_error_deg": ("deg", "RMS error over the maneuver"),
    "peak_current_a": ("A", "peak |armature current|"),
    "peak_spring_torque_nm": ("N*m", "peak |spring torque|"),
    **{s: ("1", f"factor on the joint's {d}") for s, d in DRIVE_SCALES.items()},
}


def results_units(columns) -> dict[str, tuple[str, str]]:
    """Column of ``results.parquet`` → (unit, description) (per-joint columns are
    ``<quantity>.<joint>``)."""
    out = {}
    for c in columns:
        if c in _UNITS:
            out[c] = _UNITS[c]
        else:
            head, _, joint = c.partition(".")
            unit, text = _PREFIX_UNITS[head]
            out[c] = (unit, f"{text}, {joint}")
    return out


def _column(table: pa.Table, name: str) -> np.ndarray:
    return table.column(name).to_numpy(zero_copy_only=False)


def parameter_columns(table: pa.Table) -> dict[str, np.ndarray]:
    """Drawn parameter → value per row: the scalar draws, and each drive factor's mean over
    the joints (``<symbol> (mean)``). Constant columns are left out."""
    out = {}
    for name in SCALAR_PARAMETERS:
        if name in table.column_names:
            out[name] = _column(table, name).astype(float)
    for symbol in DRIVE_SCALES:
        cols = [c for c in table.column_names if c.startswith(symbol + ".")]
        if cols:
            out[f"{symbol} (mean)"] = np.mean([_column(table, c) for c in cols], axis=0)
    return {k: v for k, v in out.items() if np.ptp(v) > 0}


def _finite(x: float) -> float | None:
    return float(x) if math.isfinite(x) else None


def rank_effects(table: pa.Table) -> list[tuple[str, float]]:
    """(parameter, Spearman ρ with the worst ankle) by decreasing |ρ| (walks with a
    measured worst ankle)."""
    y = _column(table, "worst_ankle_deg").astype(float)
    ok = np.isfinite(y)
    out = []
    for name, x in parameter_columns(table).items():
        if ok.sum() > 2 and np.ptp(x[ok]) > 0:
            rho = float(spearmanr(x[ok], y[ok]).statistic)
            if math.isfinite(rho):
                out.append((name, rho))
    return sorted(out, key=lambda p: -abs(p[1]))


def summarize(table: pa.Table, controllers) -> dict:
    """The per-controller block (module docstring) and the parameters ranked by effect."""
    ctrl = _column(table, "controller")
    out = {}
    for name in controllers:
        sub = table.filter(pa.array(ctrl == name))
        fell = _column(sub, "fell").astype(bool)
        failed = np.array([bool(e) for e in _column(sub, "error")])
        ankle = _column(sub, "worst_ankle_deg").astype(float)
        measured = ankle[np.isfinite(ankle)]
        n = sub.num_rows
        out[name] = {
            "walks": n, "failed": int(failed.sum()),
            "fell_fraction": float(fell.mean()) if n else None,
            "sub_degree_fraction": float(_column(sub, "sub_degree").astype(bool).mean())
            if n else None,
            "median_worst_ankle_deg": _finite(float(np.median(measured)))
            if measured.size else None,
            "p95_worst_ankle_deg": _finite(float(np.percentile(measured, 95)))
            if measured.size else None,
            "rank_correlation_worst_ankle": [{"parameter": p, "spearman_rho": r}
                                             for p, r in rank_effects(sub)[:5]],
        }
    return out


def plot_figures(table: pa.Table, controllers, out: Path, bins: int = 8) -> list[Path]:
    """Write ``success.png``, ``worst_ankle.png`` and ``pairs.png`` into ``out``."""
    from rh2_sim.plotting import legend_beside, new_figure

    ctrl = _column(table, "controller")
    params = parameter_columns(table)
    paths = []
    # success fraction against each drawn parameter
    names = list(params)
    ncol = 3
    nrow = max(1, -(-len(names) // ncol))
    fig = new_figure(figsize=(11.0, 2.4 * nrow + 0.6), layout="constrained")
    axes = fig.subplots(nrow, ncol, squeeze=False)
    for ax, name in zip(axes.flat, names, strict=False):
        for k, c in enumerate(controllers):
            m = ctrl == c
            x, ok = params[name][m], _column(table, "sub_degree").astype(bool)[m]
            edges = np.linspace(x.min(), x.max(), bins + 1)
            which = np.clip(np.digitize(x, edges) - 1, 0, bins - 1)
            frac = [ok[which == b].mean() if np.any(which == b) else np.nan
                    for b in range(bins)]
            ax.plot(0.5 * (edges[:-1] + edges[1:]), frac, "o-", color=f"C{k}", label=c,
                    markersize=3)
        ax.set_xlabel(name, fontsize=8)
        ax.set_ylim(-0.05, 1.05)
        ax.set_ylabel("sub-degree fraction", fontsize=8)
    for ax in list(axes.flat)[len(names):]:
        ax.set_visible(False)
    if names:
        legend_beside(axes.flat[ncol - 1 if len(names) >= ncol else len(names) - 1])
    paths.append(out / "success.png")
    fig.savefig(paths[-1], dpi=110)
    # worst-ankle histogram per controller
    fig = new_figure(figsize=(9.0, 2.2 * len(controllers) + 0.6), layout="constrained")
    axes = fig.subplots(len(controllers), 1, sharex=True, squeeze=False)
    ankle = _column(table, "worst_ankle_deg").astype(float)
    finite = ankle[np.isfinite(ankle)]
    hi = float(np.percentile(finite, 99)) if finite.size else 1.0
    edges = np.linspace(0.0, max(hi, 1.0), 40)
    for k, (ax, c) in enumerate(zip(axes[:, 0], controllers, strict=True)):
        a = ankle[(ctrl == c) & np.isfinite(ankle)]
        ax.hist(np.minimum(a, edges[-1]), bins=edges, color=f"C{k}", edgecolor="white",
                linewidth=0.3, label=c)
        ax.axvline(1.0, color="k", linestyle="--", linewidth=1.0, label="1°")
        ax.set_ylabel("walks [count]")
        ax.set_title(f"{c}: {a.size} walks with a measured worst ankle", fontsize=9)
        legend_beside(ax)
    axes[-1, 0].set_xlabel("worst ankle max |error| [deg] (last bin: beyond)")
    paths.append(out / "worst_ankle.png")
    fig.savefig(paths[-1], dpi=110)
    # the two parameters that matter most, per controller
    fig = new_figure(figsize=(5.0 * len(controllers), 4.0), layout="constrained")
    axes = fig.subplots(1, len(controllers), squeeze=False)
    for ax, c in zip(axes[0], controllers, strict=True):
        m = ctrl == c
        sub = table.filter(pa.array(m))
        ranked = rank_effects(sub)
        if len(ranked) < 2:
            ax.set_title(f"{c}: fewer than two parameters to rank", fontsize=9)
            continue
        (px, rx), (py, ry) = ranked[:2]
        sc = ax.scatter(params[px][m], params[py][m], c=np.minimum(ankle[m], edges[-1]),
                        cmap="viridis", s=12)
        ax.set_xlabel(f"{px} (ρ = {rx:+.2f})")
        ax.set_ylabel(f"{py} (ρ = {ry:+.2f})")
        ax.set_title(f"{c}: worst ankle [deg]", fontsize=9)
        fig.colorbar(sc, ax=ax)
    paths.append(out / "pairs.png")
    fig.savefig(paths[-1], dpi=110)
    return paths
