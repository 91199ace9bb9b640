"""``rh2-sim joint``: the single-joint benchmark (paper Table 1, Fig. 5)."""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

from rh2_sim.commands.options import (
    add_controllers,
    add_no_progress,
    add_scenario,
    add_thermal_arguments,
)
from rh2_sim.errors import ConfigError
from rh2_sim.run_directory import atomic_run_dir, check_destination, default_run_dir

__all__ = ["BENCHMARK_JOINT", "add_arguments", "run"]

BENCHMARK_JOINT = "table2_joint"
"""Label of the benchmark's one joint (Table 2's actuator) on ``arrays.npz``'s joint axis."""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.description = (
        "Run every controller on Table 2's nominal joint (one MuJoCo model, one row each): "
        "reference A_u sin(2π f_u t) [rad], load A_d sin(2π f_d t) [N·m], 2.4 ms cycle, "
        "T_sc 2 ms, T_ca 4 ms, encoder noise σ 5e-5 rad (scenario file). Prints Table 1 and "
        "writes a run directory: scenario.toml, summary.json, arrays.npz, fig5.png.")
    add_scenario(parser, "feasible", "paper | feasible | PATH to a scenario TOML")
    add_controllers(parser, "all")
    parser.add_argument("--duration", type=float, default=None, metavar="S",
                        help="measured window after the pre-roll [s] (default: the scenario's, 10)")
    parser.add_argument("--pre-roll", type=float, default=None, metavar="S",
                        help="settling period before the window, simulated and reported "
                             "[s] (default: the scenario's, 1)")
    parser.add_argument("--seed", type=int, default=None,
                        help="encoder-noise seed (default: the scenario's, 0)")
    parser.add_argument("--gains", default=None, metavar="NAME|PATH",
                        help="gains file name or PATH, '' for the controllers' defaults "
                             "(default: the scenario's tuned gains in rh2_sim/data/gains)")
    parser.add_argument("--out", type=Path, default=None, metavar="DIR",
                        help="run directory (default: runs/joint-<scenario>-<timestamp>)")
    add_thermal_arguments(parser)
    add_no_progress(parser)


def _table(result):
    from rich.markup import escape
    from rich.table import Table

    t = Table(title=f"Table 1 — scenario '{result.scenario.name}', window "
                    f"[{result.scenario.pre_roll_s:g}, "
                    f"{result.scenario.pre_roll_s + result.scenario.duration_s:g}) s")
    for col in ("controller", "mean|e| [rad]", "median|e| [rad]", "max|e| [rad]",
                "RMS e [rad]", "FFT mean u_m [-]", "centroid [Hz]", "saturated [%]",
                "pre-roll mean|e| [rad]"):
        t.add_column(escape(col), justify="right")  # else rich reads "[rad]" as a style tag
    for n in result.names:
        m, p = result.metrics[n], result.pre_roll_metrics.get(n)
        t.add_row(n + (" (diverged)" if result.diverged[n] else ""),
                  f"{m.mean_abs_error_rad:.5f}", f"{m.median_abs_error_rad:.5f}",
                  f"{m.max_abs_error_rad:.5f}", f"{m.rms_error_rad:.5f}",
                  f"{m.control_fft_mean:.5f}", f"{m.control_spectral_centroid_hz:.1f}",
                  f"{100 * m.saturation_fraction:.1f}",
                  "-" if p is None else f"{p.mean_abs_error_rad:.5f}")
    return t


def _print_thermal(summary: dict, err) -> None:
    """With the thermal model on: each controller's peak winding temperature, and a
    ``warning:`` line (stderr) for each above the motor's limit."""
    thermal = summary.get("thermal")
    if not thermal:
        return
    c, joints = thermal["conditions"], thermal["joints"]
    print(f"winding temperature (ambient {c['ambient_c']:g} °C, start "
          f"{c['initial_temperature_c']:g} °C), peak: " + ", ".join(
              f"{n} {j['peak_winding_temperature_c']:.1f} °C" for n, j in joints.items()))
    for n, j in thermal["joints"].items():
        if j["over_limit"]:
            err.print(f"warning: {n} winding reached {j['peak_winding_temperature_c']:.1f} °C, "
                      f"above its limit {j['max_winding_temperature_c']:.1f} °C",
                      highlight=False, markup=False)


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

    from rh2_sim.commands.options import controller_names, thermal_conditions
    from rh2_sim.memory import check_fits, format_seconds
    from rh2_sim.progress import progress_bar, progress_enabled
    from rh2_sim.provenance import provenance
    from rh2_sim.simulation.recording import Recording
    from rh2_sim.studies.benchmark import run_benchmark
    from rh2_sim.studies.figures import plot_fig5
    from rh2_sim.studies.gains import gains_path, load_gains
    from rh2_sim.studies.scenario import load_scenario, scenario_to_toml

    for flag, v in (("--duration", args.duration), ("--pre-roll", args.pre_roll)):
        if v is not None and not (math.isfinite(v) and v >= 0
                                  and (flag != "--duration" or v > 0)):
            raise ConfigError(f"{flag} = {v!r} is invalid; allowed: a number "
                              f"{'> 0' if flag == '--duration' else '>= 0'} [s], finite")
    if args.seed is not None and args.seed < 0:
        raise ConfigError(f"--seed = {args.seed!r} is invalid; allowed: an integer >= 0")
    scenario = load_scenario(args.scenario)
    names = controller_names(args.controllers)
    thermal = thermal_conditions(args)
    if thermal is not None:  # the winding limit against the temperatures, before any work
        from rh2_sim.studies.benchmark import thermal_fixture_params

        thermal_fixture_params(thermal)
    gains = None if args.gains is None else load_gains(args.gains)
    out = check_destination(args.out or default_run_dir("joint", scenario.name))
    prov = provenance(getattr(args, "argv", None))
    err = Console(stderr=True)
    source = scenario.gains if args.gains is None else args.gains
    if source:  # say so when a gains file leaves a controller on its package defaults
        missing = [n for n in names if n not in (gains if gains is not None
                                                 else load_gains(source))]
        if missing:
            err.print(f"note: {gains_path(source)} has no table for {', '.join(missing)}: "
                      "package defaults")
    duration = args.duration if args.duration is not None else scenario.duration_s
    total = (args.pre_roll if args.pre_roll is not None else scenario.pre_roll_s) + duration
    check_fits(f"joint --duration {format_seconds(duration)} s with {len(names)} controllers",
               Recording.bytes_for(total / scenario.bus.cycle_s, len(names)))
    bar, task = progress_bar(f"simulating {len(names)} controllers", total, unit="s",
                             enabled=progress_enabled(args.no_progress), transient=True)
    with bar:
        result = run_benchmark(scenario, names, gains=gains, duration_s=args.duration,
                               pre_roll_s=args.pre_roll, seed=args.seed,
                               on_tick=lambda k, t: bar.update(task, completed=t)
                               if k % 50 == 0 else None, **({} if thermal is None else
                                                           {"thermal": thermal}))
    Console(width=None if sys.stdout.isatty() else 150).print(_table(result))
    summary = result.summary()
    _print_thermal(summary, err)
    summary["faults"] = _fault_record(result)
    summary["provenance"] = prov
    run_info = {"provenance": prov, "timing": summary["timing"]}  # the run blocks alone
    with atomic_run_dir(out) as tmp:
        (tmp / "scenario.toml").write_text(scenario_to_toml(result.scenario), "utf-8")
        (tmp / "summary.json").write_text(json.dumps(summary, indent=2, default=str), "utf-8")
        (tmp / "run.json").write_text(json.dumps(run_info, indent=2), "utf-8")
        result.recording.save(tmp / "arrays.npz", controllers=result.names,
                              joints=[BENCHMARK_JOINT])
        plot_fig5(result, tmp / "fig5.png")
    simulated_s = result.scenario.pre_roll_s + result.scenario.duration_s
    print(f"wrote {out}  (wall time {result.wall_time_s:.1f} s to simulate "
          f"{simulated_s:g} s of {len(result.names)} controllers)")
    return 0
