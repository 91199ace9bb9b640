"""``rh2-sim tune``: identify PID+FF's model, then SQP-tune the controllers' gains.

Writes a run directory (default ``runs/tune-<scenario>-<timestamp>``): ``gains.toml``, the
scenario's gains file with the tuned controllers' tables replaced (use it with ``rh2-sim
joint --gains DIR/gains.toml``), and ``identified_model.toml``. The package's data files
(``rh2_sim/data/gains/<gains>.toml``, ``rh2_sim/data/identified/nominal_second_order.toml``)
change only with ``--install``, and then only the tuned controllers' tables of the gains
file (and the model if ``pidff`` was tuned). Every destination is checked before any work.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from dataclasses import asdict, dataclass, replace
from pathlib import Path

from rh2_sim.commands.options import add_controllers, add_scenario
from rh2_sim.errors import ConfigError
from rh2_sim.run_directory import (
    atomic_run_dir,
    check_destination,
    check_parent_writable,
    write_atomic,
)

__all__ = ["add_arguments", "run"]

GAINS_NAME = "gains.toml"
MODEL_NAME = "identified_model.toml"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_scenario(parser, "feasible", "paper | feasible | PATH to a scenario TOML")
    add_controllers(parser, "all", tunable_only=True)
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
    parser.add_argument("--out", type=Path, default=None, metavar="DIR",
                        help="run directory for gains.toml and identified_model.toml "
                             "(default: runs/tune-<scenario>-<timestamp>)")
    parser.add_argument("--install", action="store_true",
                        help="also merge the tuned controllers' tables into the package's "
                             "gains file of the scenario (rh2_sim/data/gains/<gains>.toml; "
                             "the other controllers' tables are kept) and, if pidff is tuned "
                             "or with --identify-only, rewrite the package's identified model")


def tuned_names(spec: str) -> tuple[str, ...]:
    """Controllers of ``--controller`` (``all``: every one with gains to tune)."""
    from rh2_sim.studies.benchmark import check_names
    from rh2_sim.studies.tuning import GAIN_SPACES

    if spec == "all":
        return tuple(GAIN_SPACES)
    names = tuple(check_names([n.strip() for n in spec.split(",")]))
    for n in names:
        if n not in GAIN_SPACES:
            raise ConfigError(f"--controller {n!r} has no gains to tune; allowed: all or "
                              f"NAME[,NAME] of {', '.join(GAIN_SPACES)}")
    return names


@dataclass(frozen=True)
class Destinations:
    """Where ``rh2-sim tune`` writes, every one checked before any work."""

    out: Path
    """The run directory."""
    base_gains: Path | None
    """The scenario's gains file the tuned tables are merged into (None: none)."""
    install_gains: Path | None = None
    """Package gains file to update (``--install``)."""
    install_model: Path | None = None
    """Package model file to rewrite (``--install`` with pidff or ``--identify-only``)."""


def check_destinations(args: argparse.Namespace, scenario, names) -> Destinations:
    """Check the run directory, the scenario's gains file (it must load) and, with
    ``--install``, the package files to be written (ConfigError)."""
    from rh2_sim.control.registry import uses_model
    from rh2_sim.studies.gains import MODEL_FILE, gains_path, load_gains

    out = args.out or Path("runs") / f"tune-{scenario.name}-{time.strftime('%Y%m%d-%H%M%S')}"
    if out.suffix == ".toml":
        raise ConfigError(f"--out = {str(out)!r} is invalid; allowed: a run directory (the "
                          f"gains are written to DIR/{GAINS_NAME})")
    out = check_destination(out)
    base = gains_path(scenario.gains) if scenario.gains else None
    if base is not None and base.exists():
        load_gains(base)  # a broken file is refused now, not after the tuning
    merge_from = base if base is not None and base.exists() else None
    if not args.install:
        return Destinations(out, merge_from)
    if base is None:
        raise ConfigError(f"--install: scenario {scenario.name!r} names no gains file "
                          "(gains = \"\"); use the run directory's gains.toml with --gains")
    install_gains = None if args.identify_only else base
    if install_gains is not None:
        check_parent_writable(install_gains, "gains file")
    model = MODEL_FILE if (args.identify_only or uses_model(names)) else None
    if model is not None:
        check_parent_writable(model, "model file")
    return Destinations(out, merge_from, install_gains, model)


def run(args: argparse.Namespace) -> int:
    from rich.console import Console

    from rh2_sim.config import dump_toml, to_dict
    from rh2_sim.provenance import provenance
    from rh2_sim.studies import gains as gains_files
    from rh2_sim.studies.autotune import TuneSettings
    from rh2_sim.studies.identification import IdentificationExperiment, identify_nominal
    from rh2_sim.studies.scenario import load_scenario

    if not (math.isfinite(args.budget) and args.budget > 0):
        raise ConfigError(f"--budget = {args.budget!r} is invalid; allowed: a finite number "
                          "> 0 [s]")
    scenario = load_scenario(args.scenario)
    if args.seed is not None:
        scenario = replace(scenario, seed=args.seed)
    names = tuned_names(args.controllers)
    settings = TuneSettings(budget_s=args.budget, max_saturation=args.max_saturation)
    dest = check_destinations(args, scenario, names)
    prov = provenance(getattr(args, "argv", None))
    stamp = f"\nprovenance: {json.dumps(prov)}"
    start = time.perf_counter()
    err = Console(stderr=True)
    exp = IdentificationExperiment()
    model, facts = identify_nominal(exp, scenario.bus)
    model_text = dump_toml(to_dict({"model": model, "experiment": exp, "facts": facts}),
                           "Identified by: rh2-sim tune (every run; --identify-only: only "
                           "this)\nDriver tracking a multisine set-point on the nominal joint, "
                           "no load; rh2_sim.studies.identification" + stamp)
    err.print(f"identified model: a1 = {model.a1:.4g} s², a2 = {model.a2:.3g} s, "
              f"a3 = {model.a3:.4f}, d = {model.input_delay_s * 1e3:.1f} ms, "
              f"R² = {model.r_squared:.4f}")
    gains_text = None
    if not args.identify_only:
        gains_text = _tune(scenario, names, settings, model, dest.base_gains, args, err,
                           stamp)
    run_info = {"provenance": prov, "timing": {"wall_time_s": time.perf_counter() - start}}
    with atomic_run_dir(dest.out) as tmp:
        (tmp / "run.json").write_text(json.dumps(run_info, indent=2) + "\n", "utf-8")
        (tmp / MODEL_NAME).write_text(model_text, "utf-8")
        if gains_text is not None:
            (tmp / GAINS_NAME).write_text(gains_text, "utf-8")
    print(f"wrote {dest.out}")
    if dest.install_gains is not None:
        assert gains_text is not None  # no install_gains with --identify-only
        dest.install_gains.parent.mkdir(parents=True, exist_ok=True)
        write_atomic(dest.install_gains, gains_text)
        print(f"installed the tuned {', '.join(names)} tables into {dest.install_gains}")
    same = _same_model(_installed_model(gains_files), model)
    if dest.install_model is not None and not same:
        write_atomic(dest.install_model, model_text)
        print(f"installed the identified model into {dest.install_model}")
    elif dest.install_model is not None:
        print(f"{dest.install_model} kept: the identified model is the same")
    elif not same:
        err.print(f"note: this model differs from the installed {gains_files.MODEL_FILE}, "
                  "which `rh2-sim joint` uses for pidff (--install with pidff updates it)")
    if gains_text is not None:
        print(f"use them: rh2-sim joint --scenario {args.scenario} --gains "
              f"{dest.out / GAINS_NAME}" + ("" if args.install else
                                             "  (or rerun with --install to make them the "
                                             "scenario's default)"))
    return 0


def _installed_model(gains_files):
    """The package's identified model, or None if it cannot be read."""
    try:
        return gains_files.load_identified_model(gains_files.MODEL_FILE)
    except ConfigError:
        return None


def _same_model(installed, model) -> bool:
    """``installed`` equals ``model`` up to float rounding (rel. 1e-9); False if None."""
    return installed is not None and all(
        math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-15)
        for a, b in zip(asdict(installed).values(), asdict(model).values(), strict=True))


def _tune(scenario, names, settings, model, base: Path | None, args, err, stamp: str) -> str:
    """Tune ``names``, check them on the full scenario, print the table; return the gains
    file's text: ``base`` (the scenario's gains file, or None) with the tuned tables merged
    in; ``stamp`` (the provenance line) ends its header."""
    from rich.progress import Progress

    from rh2_sim.studies.autotune import gains_file_tables, tune_scenario
    from rh2_sim.studies.benchmark import run_benchmark
    from rh2_sim.studies.gains import merge_gains_text

    with Progress(console=err, disable=not sys.stderr.isatty()) as bar:
        tasks = {n: bar.add_task(f"{n:6s}", total=settings.budget_s) for n in names}
        t0: dict[str, float] = {}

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
    cmd = (f"rh2-sim tune --scenario {args.scenario} --controller {','.join(names)} "
           f"--budget {args.budget:g} --max-saturation {args.max_saturation:g}"
           + (f" --seed {args.seed}" if args.seed is not None else ""))
    what = (f"SLSQP on mean |e|, saturated fraction <= {settings.max_saturation:g}"
            if settings.constrained else "SLSQP on mean |e|, no saturation constraint")
    tables = gains_file_tables(results, scenario, settings, check)
    if base is None:
        return_text = merge_gains_text(None, tables, f"Generated by: {cmd}\n{what}; see "
                                                     "docs/reproduction.md" + stamp)
    else:
        return_text = merge_gains_text(base.read_text("utf-8"), tables,
                                       f"Tuned {', '.join(names)} by: {cmd}\n{what}; the "
                                       f"other tables as in {base.name}" + stamp)
    for n, (_, res) in results.items():
        m = check[n]
        status = ("" if not settings.constrained else
                  "  constraint met" if m.saturation_fraction <= settings.max_saturation else
                  f"  CONSTRAINT NOT MET (> {settings.max_saturation:.0%})")
        how = "" if res is None else (f"  ({res.n_evaluations} runs, "
                                      f"{'budget' if res.stopped_by_budget else res.message})")
        print(f"{n:6s} mean|e| {m.mean_abs_error_rad:.5f} rad  saturated "
              f"{m.saturation_fraction:6.1%}{status}{how}")
    return return_text
