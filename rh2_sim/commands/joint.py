"""``rh2-sim joint``: the single-joint benchmark (paper Table 1, Fig. 5)."""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

from rh2_sim.errors import ConfigError
from rh2_sim.rundir import atomic_run_dir, check_destination

__all__ = ["add_arguments", "run"]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.description = (
        "Run every controller on Table 2's nominal joint (one MuJoCo model, one row each): "
        "reference A_u sin(2π f_u t) [rad], load A_d sin(2π f_d t) [N·m], 2.4 ms cycle, "
        "T_sc 2 ms, T_ca 4 ms, encoder noise σ 5e-5 rad (scenario file). Prints Table 1 and "
        "writes a run directory: scenario.toml, summary.json, arrays.npz, fig5.png.")
    parser.add_argument("--scenario", default="feasible",
                        help="paper | feasible | PATH to a scenario TOML (default: feasible)")
    parser.add_argument("--controller", default="all",
                        help="all | NAME[,NAME] of pid, hlpid, pidff, ipid, ipid2, adrc "
                             "(default: all)")
    parser.add_argument("--duration", type=float, default=None, metavar="S",
                        help="measured window after the pre-roll [s] (default: scenario's, 10)")
    parser.add_argument("--pre-roll", type=float, default=None, metavar="S",
                        help="settling period before the window, simulated and reported "
                             "[s] (default: scenario's, 1)")
    parser.add_argument("--seed", type=int, default=None,
                        help="encoder-noise seed (default: scenario's, 0)")
    parser.add_argument("--gains", default=None,
                        help="gains file name or PATH ('' = controller defaults; default: the "
                             "scenario's tuned gains in rh2_sim/data/gains)")
    parser.add_argument("--out", type=Path, default=None, metavar="DIR",
                        help="run directory (default: runs/joint-<scenario>-<timestamp>)")


def _table(result):
    from rich.table import Table

    t = Table(title=f"Table 1 — scenario '{result.scenario.name}', window "
                    f"[{result.scenario.pre_roll_s:g}, "
                    f"{result.scenario.pre_roll_s + result.scenario.duration_s:g}) s")
    for col in ("controller", "mean|e| [rad]", "median|e| [rad]", "max|e| [rad]",
                "RMS e [rad]", "FFT mean u_m", "centroid [Hz]", "saturated", "pre-roll mean|e|"):
        t.add_column(col, justify="right")
    for n in result.names:
        m, p = result.metrics[n], result.pre_roll_metrics.get(n)
        t.add_row(n + (" (diverged)" if result.diverged[n] else ""),
                  f"{m.mean_abs_error_rad:.5f}", f"{m.median_abs_error_rad:.5f}",
                  f"{m.max_abs_error_rad:.5f}", f"{m.rms_error_rad:.5f}",
                  f"{m.control_fft_mean:.5f}", f"{m.control_spectral_centroid_hz:.1f}",
                  f"{m.saturation_fraction:.1%}",
                  "-" if p is None else f"{p.mean_abs_error_rad:.5f}")
    return t


def _fault_record(result) -> dict:
    """The scenario's bus faults and, per controller, the ticks on which it held its last
    valid input (sample lost or encoder out) and the driver kept the previous command."""
    from dataclasses import asdict

    rec = result.recording
    return {**asdict(result.scenario.bus.faults), "ticks": int(rec.time_s.size),
            "held_samples": {n: int((~rec.sample_valid[:, i]).sum())
                             for i, n in enumerate(result.names)},
            "kept_commands": {n: int((~rec.command_delivered[:, i]).sum())
                              for i, n in enumerate(result.names)}}


def run(args: argparse.Namespace) -> int:
    from rich.console import Console
    from rich.progress import Progress

    from rh2_sim.control import CONTROLLER_NAMES
    from rh2_sim.studies.benchmark import check_names, run_benchmark
    from rh2_sim.studies.figures import plot_fig5
    from rh2_sim.studies.gains import gains_path, load_gains
    from rh2_sim.studies.scenario import load_scenario, scenario_to_toml

    for flag, v in (("--duration", args.duration), ("--pre-roll", args.pre_roll)):
        if v is not None and not (v >= 0 and (flag != "--duration" or v > 0)):
            raise ConfigError(f"{flag} = {v!r} is invalid; allowed: a number "
                              f"{'> 0' if flag == '--duration' else '>= 0'} [s]")
    if args.seed is not None and args.seed < 0:
        raise ConfigError(f"--seed = {args.seed!r} is invalid; allowed: an integer >= 0")
    scenario = load_scenario(args.scenario)
    names = CONTROLLER_NAMES if args.controller == "all" else check_names(
        [n.strip() for n in args.controller.split(",")])
    gains = None if args.gains is None else load_gains(args.gains)
    out = check_destination(
        args.out or Path("runs") / f"joint-{scenario.name}-{time.strftime('%Y%m%d-%H%M%S')}")
    err = Console(stderr=True)
    source = scenario.gains if args.gains is None else args.gains
    if source:  # say so when a gains file leaves a controller on its package defaults
        missing = [n for n in names if n not in (gains if gains is not None
                                                 else load_gains(source))]
        if missing:
            err.print(f"note: {gains_path(source)} has no table for {', '.join(missing)}: "
                      "package defaults")
    total = (args.pre_roll if args.pre_roll is not None else scenario.pre_roll_s) + (
        args.duration if args.duration is not None else scenario.duration_s)
    with Progress(console=err, disable=not sys.stderr.isatty(), transient=True) as bar:
        task = bar.add_task(f"simulating {len(names)} controllers", total=total)
        result = run_benchmark(scenario, names, gains=gains, duration_s=args.duration,
                               pre_roll_s=args.pre_roll, seed=args.seed,
                               on_tick=lambda k, t: bar.update(task, completed=t)
                               if k % 50 == 0 else None)
    Console(width=None if sys.stdout.isatty() else 150).print(_table(result))
    summary = result.summary()
    summary["faults"] = _fault_record(result)
    run_info = {"wall_time_s": summary.pop("wall_time_s")}  # summary.json: inputs alone
    with atomic_run_dir(out) as tmp:
        (tmp / "scenario.toml").write_text(scenario_to_toml(result.scenario), "utf-8")
        (tmp / "summary.json").write_text(json.dumps(summary, indent=2, default=str), "utf-8")
        (tmp / "run.json").write_text(json.dumps(run_info, indent=2), "utf-8")
        result.recording.save(tmp / "arrays.npz")
        plot_fig5(result, tmp / "fig5.png")
    print(f"wrote {out}  ({result.wall_time_s:.1f} s of simulation)")
    return 0
