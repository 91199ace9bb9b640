"""``rh2-sim tune``: identify PID+FF's model, then SQP-tune the controllers' gains.

Writes ``rh2_sim/data/identified/nominal_second_order.toml`` and
``rh2_sim/data/gains/<scenario>.toml`` (the versioned files the benchmark uses by default).
"""

from __future__ import annotations

import argparse
import json
import sys
from dataclasses import asdict, replace
from pathlib import Path

from rh2_sim.commands.options import add_controllers, add_scenario
from rh2_sim.errors import ConfigError
from rh2_sim.rundir import check_parent_writable, write_atomic

__all__ = ["add_arguments", "run"]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_scenario(parser, "feasible", "paper | feasible | PATH to a scenario TOML")
    add_controllers(parser, "all", "hlpid, pidff, ipid, ipid2, adrc; pid has no gains")
    parser.add_argument("--budget", type=float, default=60.0,
                        help="wall-clock budget per controller [s] (default: 60)")
    parser.add_argument("--max-saturation", type=float, default=0.05, metavar="S",
                        help="constraint: fraction of ticks with the motor voltage clamped "
                             "≤ S; 1 disables it, e.g. for the paper-literal scenario, which "
                             "saturates by construction (default: 0.05)")
    parser.add_argument("--seed", type=int, default=None,
                        help="encoder-noise seed (default: the scenario's)")
    parser.add_argument("--identify-only", action="store_true",
                        help="only rerun the identification experiment and write its model")
    parser.add_argument("--out", type=Path, default=None,
                        help="gains file to write (default: rh2_sim/data/gains/<scenario>.toml)")


def _write(path: Path, text: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    write_atomic(path, text)


def run(args: argparse.Namespace) -> int:
    from rich.console import Console
    from rich.progress import Progress

    from rh2_sim.control import CONTROLLER_NAMES
    from rh2_sim.provenance import provenance
    from rh2_sim.studies.autotune import TuneSettings, gains_file_tables, tune_scenario
    from rh2_sim.studies.benchmark import check_names, run_benchmark
    from rh2_sim.studies.gains import MODEL_FILE, gains_path, toml_text
    from rh2_sim.studies.identification import IdentificationExperiment, identify_nominal
    from rh2_sim.studies.scenario import load_scenario

    if not args.budget > 0:
        raise ConfigError(f"--budget = {args.budget!r} is invalid; allowed: a number > 0 [s]")
    scenario = load_scenario(args.scenario)
    if args.seed is not None:
        scenario = replace(scenario, seed=args.seed)
    names = CONTROLLER_NAMES if args.controllers == "all" else check_names(
        args.controllers.split(","))
    settings = TuneSettings(budget_s=args.budget, max_saturation=args.max_saturation)
    out = args.out or gains_path(scenario.name)
    check_parent_writable(out, "gains file")  # before any file is rewritten
    stamp = f"\nprovenance: {json.dumps(provenance(getattr(args, 'argv', None)))}"
    err = Console(stderr=True)
    exp = IdentificationExperiment()
    model, facts = identify_nominal(exp, scenario.bus)
    _write(MODEL_FILE, toml_text({"model": asdict(model), "experiment": asdict(exp),
                                  "facts": facts},
                                 "Identified by: rh2-sim tune --identify-only (any rh2-sim tune"
                                 " reruns it)\nDriver tracking a multisine set-point on the "
                                 "nominal joint, no load; rh2_sim.studies.identification"
                                 + stamp))
    err.print(f"identified model: a1 = {model.a1:.4g} s², a2 = {model.a2:.3g} s, "
              f"a3 = {model.a3:.4f}, d = {model.input_delay_s * 1e3:.1f} ms, "
              f"R² = {model.r_squared:.4f} -> {MODEL_FILE}")
    if args.identify_only:
        return 0
    with Progress(console=err, disable=not sys.stderr.isatty()) as bar:
        tasks = {n: bar.add_task(f"{n:6s}", total=settings.budget_s) for n in names}
        import time
        t0 = {}

        def on_eval(name: str, best: float) -> None:
            t0.setdefault(name, time.perf_counter())
            bar.update(tasks[name], completed=time.perf_counter() - t0[name],
                       description=f"{name:6s} best mean|e| {best:.5f} rad")
        results = tune_scenario(scenario, names, settings, model, on_eval)
        for n in names:
            bar.update(tasks[n], completed=settings.budget_s)
    err.print(f"checking the tuned gains on the full scenario "
              f"({scenario.pre_roll_s:g} s + {scenario.duration_s:g} s)")
    check = run_benchmark(scenario, list(results), gains={n: g for n, (g, _) in results.items()},
                          model=model).metrics
    cmd = (f"rh2-sim tune --scenario {args.scenario} --budget {args.budget:g} "
           f"--max-saturation {args.max_saturation:g}"
           + (f" --seed {args.seed}" if args.seed is not None else ""))
    what = (f"SLSQP on mean |e|, saturated fraction <= {settings.max_saturation:g}"
            if settings.constrained else "SLSQP on mean |e|, no saturation constraint")
    _write(out, toml_text(gains_file_tables(results, scenario, settings, check),
                          f"Generated by: {cmd}\n{what}; see docs/reproduction.md{stamp}"))
    for n, (_, res) in results.items():
        m = check[n]
        status = ("" if not settings.constrained else
                  "  constraint met" if m.saturation_fraction <= settings.max_saturation else
                  f"  CONSTRAINT NOT MET (> {settings.max_saturation:.0%})")
        how = "" if res is None else (f"  ({res.n_evaluations} runs, "
                                      f"{'budget' if res.stopped_by_budget else res.message})")
        print(f"{n:6s} mean|e| {m.mean_abs_error_rad:.5f} rad  saturated "
              f"{m.saturation_fraction:6.1%}{status}{how}")
    print(f"wrote {out}")
    return 0
