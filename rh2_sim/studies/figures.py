"""Fig. 5 of the paper: position, error and control action of every controller, overlaid.

Panel (a) spans the whole run (pre-roll and Table 1 window): the peak |e| of each reference
period, so a controller whose error grows over the window shows it. Panels (b)-(d) are a
detail of ``span_s`` around the end of the pre-roll. Angles in degrees; the legend quotes
Table 1's mean|e| in rad, as Table 1 prints it.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from rh2_sim.control import registry
from rh2_sim.plotting import label_bands, legend_beside, new_figure
from rh2_sim.studies.benchmark import BenchmarkResult

__all__ = ["plot_fig5", "fig5_figure"]

_PRE_ROLL = "0.88"
_DETAIL = "#fff3c4"


def _color(name: str) -> str | None:
    """The controller's colour (:attr:`~rh2_sim.control.spec.ControllerSpec.color`); None
    for a name that is not registered (matplotlib then picks one)."""
    return registry.get(name).color if name in registry.names() else None


def _finite(x: np.ndarray) -> np.ndarray:
    return np.where(np.isfinite(x), x, np.nan)


def _peak_per_period(t: np.ndarray, e_deg: np.ndarray, period_s: float):
    """Start time [s] and peak |e| of each whole ``period_s`` of ``e_deg`` (n_tick, n)."""
    dt = float(t[1] - t[0]) if t.size > 1 else period_s
    n = max(1, int(round(period_s / dt)))
    m = e_deg.shape[0] // n
    if m == 0:
        return t[:1], np.nanmax(np.abs(e_deg), axis=0, keepdims=True)
    blocks = np.abs(e_deg[: m * n]).reshape(m, n, -1)
    return t[: m * n: n], np.nanmax(blocks, axis=1)


def _shade_pre_roll(ax, pre_roll_s: float, start_s: float, stop_s: float) -> None:
    """Shade the pre-roll on ``ax``; name it and the Table 1 window, as far as they fall in
    [start_s, stop_s], along the top."""
    bands = {}
    if pre_roll_s > start_s:
        ax.axvspan(0.0, pre_roll_s, color=_PRE_ROLL, zorder=0, lw=0,
                   label="pre-roll (not in Table 1)")
        bands["pre-roll"] = (start_s, min(pre_roll_s, stop_s))
    if stop_s > pre_roll_s:
        bands["Table 1 window"] = (max(start_s, pre_roll_s), stop_s)
    label_bands(ax, bands, fontsize=8)


def fig5_figure(result: BenchmarkResult, span_s: float = 1.0):
    """Fig. 5 as a matplotlib Figure (not managed by pyplot)."""
    rec, s = result.recording, result.scenario
    stop_s = s.pre_roll_s + s.duration_s
    t0 = max(0.0, s.pre_roll_s - 0.4 * span_s)
    keep = (rec.time_s >= t0) & (rec.time_s < t0 + span_s)
    t = rec.time_s[keep]
    err_deg = np.degrees(_finite(rec.error_rad[..., 0]))
    period_s = 1.0 / s.reference_frequency_hz if s.reference_frequency_hz > 0 else 0.2
    tp, peak = _peak_per_period(rec.time_s, err_deg, period_s)

    fig = new_figure(figsize=(12, 11), layout="constrained")
    axes = fig.subplots(4, 1, height_ratios=(1.1, 1, 1, 1))
    whole, pos, err, act = axes
    _shade_pre_roll(whole, s.pre_roll_s, 0.0, stop_s)
    whole.axvspan(t0, t0 + span_s, color=_DETAIL, zorder=0, lw=0, label="detail (b)–(d)")
    for k, name in enumerate(result.names):
        m = result.metrics[name]
        lab = (f"{name}  {m.mean_abs_error_rad:.4f} rad, {m.saturation_fraction:.0%}"
               + (" (diverged)" if result.diverged[name] else ""))
        whole.step(np.append(tp, stop_s), np.append(peak[:, k], peak[-1, k]), where="post",
                   color=_color(name), lw=1.3, label=lab)
    if np.nanmin(peak, initial=np.inf) > 0:
        whole.set_yscale("log")
    whole.set_xlim(0.0, stop_s)
    whole.set_ylabel(f"peak |e| per {period_s:g} s [deg]")
    whole.set_xlabel(f"time t [s] (Table 1 window: [{s.pre_roll_s:g}, {stop_s:g}) s, "
                     "unshaded)")
    whole.set_title("(a) whole run: peak |θ_d − θ_l| in each reference period", fontsize=10)
    legend_beside(whole, title="Table 1: mean|e|, saturated", title_fontsize=8)

    pos.plot(t, np.degrees(rec.reference_rad[keep, 0, 0]), "k--", lw=2.0,
             label="reference θ_d")
    for k, name in enumerate(result.names):
        c = _color(name)
        pos.plot(t, np.degrees(_finite(rec.link_rad[keep, k, 0])), color=c, lw=1.2, label=name)
        err.plot(t, err_deg[keep, k], color=c, lw=1.0, label=name)
        act.plot(t, rec.voltage_modulation[keep, k, 0], color=c, lw=0.8, label=name)
    act.set_ylim(-1.1, 1.1)
    labels = ("(b) link position θ_l [deg]", "(c) error θ_d − θ_l [deg]",
              "(d) control action u_m = V/E [-]")
    for ax, lab in zip((pos, err, act), labels, strict=True):
        _shade_pre_roll(ax, s.pre_roll_s, t0, min(t0 + span_s, stop_s))
        ax.set_xlim(t0, t0 + span_s)
        ax.set_ylabel(lab)
    for ax in axes:
        ax.grid(alpha=0.3)
    pos.sharex(err)
    err.sharex(act)
    legend_beside(pos)
    act.set_xlabel("time t [s] (grey: pre-roll, not in the Table 1 window)")
    fig.suptitle(f"Fig. 5 — scenario '{s.name}': A_u = {s.reference_amplitude_rad:g} rad "
                 f"({np.degrees(s.reference_amplitude_rad):.2g}°) at "
                 f"{s.reference_frequency_hz:g} Hz, load {s.load_amplitude_nm:g} N·m at "
                 f"{s.load_frequency_hz:g} Hz")
    return fig


def plot_fig5(result: BenchmarkResult, path: str | Path, span_s: float = 1.0) -> Path:
    """Write Fig. 5 as PNG: (a) the whole run, (b)-(d) ``span_s`` [s] around the end of
    the pre-roll (grey)."""
    fig = fig5_figure(result, span_s)
    path = Path(path)
    fig.savefig(path, dpi=110)
    return path
