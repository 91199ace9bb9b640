"""Monte Carlo summary (``summary.json``) and Fig. 6 (J_tot histograms).

Definitions: a sample is *valid* when J_tot ≤ ``valid_j_tot``; *diverged* when its loop ran
away (J_tot = inf). ``valid_fraction`` and ``diverged_fraction`` are over all samples;
``median_j_tot`` and ``p95_j_tot`` over all samples too, a diverged one counting as
J_tot = +inf (so a median or p95 may be ``null`` = inf when enough samples diverge).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pyarrow as pa

__all__ = ["summarize", "plot_fig6", "fig6_figure", "FIG6_J_MAX", "RESULTS_UNITS", "with_units"]


def _results_units() -> dict[str, tuple[str, str]]:
    from rh2_sim.params import TABLE2

    cols = {"sample": ("index", "sample number, 0 .. samples - 1"),
            "controller": ("name", "controller of the row"),
            "batch": ("index", "batch that simulated the sample")}
    cols.update({r.symbol: (r.unit, f"{r.description}: the value simulated (delays rounded "
                                    f"to the physics step, floors applied)") for r in TABLE2})
    cols.update({
        "noise_seed": ("1", "encoder-noise seed of the sample (the same for every controller)"),
        "j_tot": ("1", "mean|e| / mean|θ_d| over the window, e = θ_d - θ_l; inf if diverged"),
        "mean_abs_error_rad": ("rad", "mean |e| over the window"),
        "max_abs_error_rad": ("rad", "max |e| over the window"),
        "saturation_fraction": ("1", "fraction of window ticks with the driver voltage "
                                     "clamped"),
        "diverged": ("bool", "runaway |θ_l| > 100 rad or non-finite metrics"),
        "valid": ("bool", "j_tot <= the study's valid_j_tot"),
    })
    return cols


RESULTS_UNITS: dict[str, tuple[str, str]] = _results_units()
"""Column of ``results.parquet`` -> (unit, description), stored as each field's Parquet
metadata ``unit`` and ``description``."""


def with_units(table: pa.Table, units: dict[str, tuple[str, str]]) -> pa.Table:
    """``table`` with every field's metadata set to ``{unit, description}`` from ``units``
    (raises :class:`ValueError` for a column ``units`` does not describe)."""
    missing = [n for n in table.column_names if n not in units]
    if missing:
        raise ValueError(f"columns without a unit: {missing}")
    fields = [f.with_metadata({"unit": units[f.name][0], "description": units[f.name][1]})
              for f in table.schema]
    return table.cast(pa.schema(fields, metadata=table.schema.metadata))

FIG6_J_MAX = 1.0
"""Upper end of Fig. 6's J_tot axis [-]; larger values and divergences share one grey bar."""


def _finite_or_none(x: float) -> float | None:
    return float(x) if np.isfinite(x) else None


def summarize(table: pa.Table, controllers, valid_j_tot: float) -> dict:
    """Per-controller statistics and paired comparisons (JSON-ready)."""
    col = {name: table.column(name).to_numpy(zero_copy_only=False)
           for name in ("controller", "sample", "j_tot", "diverged", "mean_abs_error_rad",
                        "saturation_fraction")}
    out: dict = {"valid_j_tot": valid_j_tot, "controllers": {}}
    j_by = {}
    for name in controllers:
        sel = col["controller"] == name
        order = np.argsort(col["sample"][sel], kind="stable")
        j = col["j_tot"][sel][order]
        j_by[name] = j
        stable = ~col["diverged"][sel]
        out["controllers"][name] = {
            "samples": int(j.size),
            "valid_fraction": float(np.mean(j <= valid_j_tot)),
            "median_j_tot": _finite_or_none(np.quantile(j, 0.5, method="inverted_cdf")),
            "p95_j_tot": _finite_or_none(np.quantile(j, 0.95, method="inverted_cdf")),
            "diverged_fraction": float(1.0 - stable.mean()),
            "median_mean_abs_error_rad": float(np.median(col["mean_abs_error_rad"][sel][stable]))
            if stable.any() else None,
            "mean_saturation_fraction": float(np.mean(col["saturation_fraction"][sel][stable]))
            if stable.any() else None,
            "fraction_j_tot_below_0.05": float(np.mean(j <= 0.05)),
        }
    names = list(controllers)
    out["paired"] = {
        f"{a}_better_than_{b}_fraction": float(np.mean(j_by[a] < j_by[b]))
        for i, a in enumerate(names) for b in names[i + 1:]
    }
    return out


def fig6_figure(table: pa.Table, controllers, valid_j_tot: float,
                j_max: float = FIG6_J_MAX, bins: int = 50):
    """One histogram of J_tot per controller, all on the same axes, as a matplotlib
    Figure (not managed by pyplot). Sample counts on integer ticks."""
    from matplotlib.ticker import MaxNLocator

    from rh2_sim.plotting import legend_beside, new_figure

    ctrl = table.column("controller").to_numpy(zero_copy_only=False)
    j_all = table.column("j_tot").to_numpy()
    edges = np.linspace(0.0, j_max, bins + 1)
    fig = new_figure(figsize=(9.0, 2.4 * len(controllers) + 0.6), layout="constrained")
    axes = fig.subplots(len(controllers), 1, sharex=True, sharey=True, squeeze=False)
    width = edges[1] - edges[0]
    for k, (ax, name) in enumerate(zip(axes[:, 0], controllers, strict=True)):
        j = j_all[ctrl == name]
        inside = j[j < j_max]
        n_over = int(j.size - inside.size)
        ax.hist(inside, bins=edges, color=f"C{k}", edgecolor="white", linewidth=0.3,
                label=f"{name}, J_tot < {j_max:g}")
        ax.bar(j_max + width, n_over, width=2 * width, color="0.6", align="edge",
               label=f"J_tot ≥ {j_max:g} or diverged")
        ax.axvline(valid_j_tot, color="k", linestyle="--", linewidth=1.0,
                   label=f"valid: J_tot ≤ {valid_j_tot:g}")
        n_div = int(np.sum(~np.isfinite(j)))
        ax.set_title(f"({chr(97 + k)}) {name}: {np.mean(j <= valid_j_tot):.1%} valid "
                     f"(J_tot ≤ {valid_j_tot:g}); grey: {n_over} with J_tot ≥ {j_max:g} "
                     f"({n_div} diverged); {j.size} samples", fontsize=9)
        ax.set_ylabel("samples [count]")
        ax.yaxis.set_major_locator(MaxNLocator(integer=True, steps=[1, 2, 2.5, 5, 10]))
        legend_beside(ax)
    axes[-1, 0].set_xlabel("J_tot = mean|e| / mean|θ_d| [-]")
    return fig


def plot_fig6(table: pa.Table, controllers, valid_j_tot: float, path: Path,
              j_max: float = FIG6_J_MAX, bins: int = 50) -> None:
    """Write :func:`fig6_figure` as PNG at ``path``."""
    fig = fig6_figure(table, controllers, valid_j_tot, j_max, bins)
    fig.savefig(path, dpi=120)
