"""Fig. 5 of the paper: position, error and control action of every controller, overlaid."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from rh2_sim.studies.benchmark import BenchmarkResult

__all__ = ["plot_fig5"]

_COLORS = {"pid": "tab:gray", "hlpid": "tab:orange", "pidff": "tab:green", "ipid": "tab:red",
           "ipid2": "tab:purple", "adrc": "tab:blue"}


def plot_fig5(result: BenchmarkResult, path: str | Path, span_s: float = 1.0) -> Path:
    """Write Fig. 5 as PNG: ``span_s`` [s] around the end of the pre-roll (shaded)."""
    from rh2_sim.plotting import new_figure

    rec, s = result.recording, result.scenario
    t0 = max(0.0, s.pre_roll_s - 0.4 * span_s)
    keep = (rec.time_s >= t0) & (rec.time_s < t0 + span_s)
    t = rec.time_s[keep]
    fig = new_figure(figsize=(10, 8.5), layout="constrained")
    axes = fig.subplots(3, 1, sharex=True)
    axes[0].plot(t, rec.reference_rad[keep, 0, 0], "k--", lw=2.0, label="reference θ_d")
    for k, name in enumerate(result.names):
        c = _COLORS.get(name)
        m = result.metrics[name]
        lab = f"{name} (mean|e| {m.mean_abs_error_rad:.4f} rad, sat {m.saturation_fraction:.0%})"
        axes[0].plot(t, rec.link_rad[keep, k, 0], color=c, lw=1.2, label=lab)
        axes[1].plot(t, rec.error_rad[keep, k, 0], color=c, lw=1.0)
        axes[2].plot(t, rec.voltage_modulation[keep, k, 0], color=c, lw=0.8)
    amp = s.reference_amplitude_rad
    err = np.abs(rec.error_rad[keep]).max()
    axes[0].set_ylim(-2.2 * amp, 2.2 * amp)
    axes[1].set_ylim(-min(err, 2.5 * amp) * 1.1, min(err, 2.5 * amp) * 1.1)
    axes[2].set_ylim(-1.1, 1.1)
    labels = ("(a) link position θ_l [rad]", "(b) error θ_d − θ_l [rad]",
              "(c) control action u_m = V/E [-]")
    for ax, lab in zip(axes, labels, strict=True):
        ax.set_ylabel(lab)
        ax.grid(alpha=0.3)
        if s.pre_roll_s > t0:
            ax.axvspan(t0, s.pre_roll_s, color="0.9", zorder=0)
    axes[0].legend(loc="upper right", fontsize=8, ncol=2)
    axes[2].set_xlabel("time t [s] (shaded: pre-roll, not in the Table 1 window)")
    fig.suptitle(f"Fig. 5 — scenario '{s.name}': A_u = {amp:g} rad at "
                 f"{s.reference_frequency_hz:g} Hz, load {s.load_amplitude_nm:g} N·m at "
                 f"{s.load_frequency_hz:g} Hz")
    path = Path(path)
    fig.savefig(path, dpi=110)
    return path
