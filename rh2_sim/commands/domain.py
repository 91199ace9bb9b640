"""``rh2-sim domain``: stable domain of each Table 2 parameter, per controller (Table 2)."""

from __future__ import annotations

import argparse
import json
import os
import time
from pathlib import Path

from rh2_sim.commands.options import add_controllers, add_no_progress, add_scenario

__all__ = ["add_arguments", "run"]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_scenario(parser, "feasible", "paper | feasible | PATH to a benchmark scenario TOML")
    add_controllers(parser, "pidff,ipid")
    parser.add_argument("--params", default=None, metavar="SYM[,SYM]",
                        help="comma-separated Table 2 symbols (default: the twelve physical "
                             "ones)")
    parser.add_argument("--duration", type=float, default=4.0, metavar="S",
                        help="measured window [s] (default: 4)")
    parser.add_argument("--pre-roll", type=float, default=1.0, metavar="S",
                        help="settling period [s] (default: 1)")
    parser.add_argument("--j-tot-max", type=float, default=1.0,
                        help="stable: J_tot <= this over the window (default: 1)")
    parser.add_argument("--cap", type=float, default=128.0,
                        help="search cap factor (default: 128)")
    parser.add_argument("--rounds", type=int, default=2,
                        help="refinement rounds (default: 2)")
    parser.add_argument("--points", type=int, default=7, help="points per round (default: 7)")
    parser.add_argument("--workers", type=int, default=None,
                        help="local processes (default: all cores)")
    parser.add_argument("--scheduler", default=None,
                        help="Dask scheduler address (default: none, local processes)")
    parser.add_argument("--out", type=Path, default=None, metavar="DIR",
                        help="run directory (default: runs/domain-<timestamp>)")
    add_no_progress(parser)


def run(args: argparse.Namespace) -> int:
    from rh2_sim.commands.options import controller_names
    from rh2_sim.memory import check_fits, format_seconds
    from rh2_sim.progress import progress_bar, progress_enabled
    from rh2_sim.provenance import provenance
    from rh2_sim.run_directory import atomic_run_dir, check_destination
    from rh2_sim.studies.domain import DomainSearch, probe_recording_bytes, search_domains
    from rh2_sim.studies.domain_report import domain_summary, domain_table
    from rh2_sim.studies.executor import open_executor
    from rh2_sim.studies.joint_case import PHYSICAL
    from rh2_sim.studies.joint_case_setup import controller_setup, scenario_case
    from rh2_sim.studies.scenario import load_scenario

    scenario = load_scenario(args.scenario)
    names = controller_names(args.controllers)
    symbols = PHYSICAL if args.params is None else tuple(
        s.strip() for s in args.params.split(","))
    gains, model, notes = controller_setup(scenario, names)
    search = DomainSearch(controllers=names, symbols=symbols, base=scenario_case(scenario),
                          pre_roll_s=args.pre_roll, duration_s=args.duration,
                          j_tot_max=args.j_tot_max, max_factor=args.cap, rounds=args.rounds,
                          points=args.points, gains=gains, pidff_model=model,
                          noise_seed=scenario.seed)
    if args.scheduler is None:  # local processes: one probe per worker at a time
        check_fits(f"domain --duration {format_seconds(search.duration_s)} s",
                   probe_recording_bytes(search) * min(len(names), args.workers or
                                                       (os.cpu_count() or 1)))
    out = check_destination(
        args.out or Path("runs") / f"domain-{time.strftime('%Y%m%d-%H%M%S')}")
    prov = provenance(getattr(args, "argv", None))
    print("; ".join(notes))
    start = time.perf_counter()
    bar, task = progress_bar("domain", 1, unit="probes",
                             enabled=progress_enabled(args.no_progress))
    with open_executor(args.scheduler, args.workers) as ex, bar:
        result = search_domains(search, ex, on_probes=lambda done, total: bar.update(
            task, completed=done, total=total))
    wall = time.perf_counter() - start
    summary = domain_summary(result, search)
    summary.update(scenario=scenario.name, notes=notes, provenance=prov,
                   timing={"wall_time_s": wall})
    table = domain_table(result, names, symbols)
    with atomic_run_dir(out) as tmp:
        (tmp / "summary.json").write_text(json.dumps(summary, indent=2) + "\n", "utf-8")
        (tmp / "table2.md").write_text(table, "utf-8")
        run_info = {"provenance": prov, "timing": summary["timing"]}
        (tmp / "run.json").write_text(json.dumps(run_info, indent=2) + "\n", "utf-8")
    print(table + "(* = stable up to the search cap)")
    print(f"{len(symbols)} parameters x {len(names)} controllers in {wall:.1f} s -> {out}")
    return 0
