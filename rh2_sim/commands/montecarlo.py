"""``rh2-sim montecarlo``: the Monte Carlo robustness study (paper Sec. 5.1, Fig. 6)."""

from __future__ import annotations

import argparse
import json
import os
import time
from pathlib import Path

from rh2_sim.commands.options import (
    add_controllers,
    add_no_progress,
    add_scenario,
    add_study_execution,
)
from rh2_sim.physics_steps import MC_PHYSICS_STEP_S

__all__ = ["add_arguments", "run"]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_scenario(parser, "feasible", "benchmark scenario for bus, gains and run length: "
                                     "paper | feasible | PATH to a scenario TOML")
    add_controllers(parser, "pidff,ipid")
    parser.add_argument("--samples", type=int, default=1000,
                        help="number of samples (default: 1000)")
    parser.add_argument("--seed", type=int, default=0, help="master seed (default: 0)")
    parser.add_argument("--duration", type=float, default=None, metavar="S",
                        help="measured window [s] (default: the scenario's)")
    parser.add_argument("--pre-roll", type=float, default=None, metavar="S",
                        help="settling period before the window [s] (default: the scenario's)")
    parser.add_argument("--batch-size", type=int, default=100,
                        help="samples per batch, one MuJoCo model each (default: 100)")
    parser.add_argument("--valid-j-tot", type=float, default=0.2,
                        help="valid sample: J_tot <= this (default: 0.2)")
    parser.add_argument("--physics-step", type=float, default=None, metavar="S",
                        help="MuJoCo step [s], a divisor of the control cycle; its "
                             "convergence table is in docs/performance.md "
                             f"(default: {MC_PHYSICS_STEP_S:g})")
    parser.add_argument("--integrator", choices=("euler", "implicitfast"), default=None,
                        help="MuJoCo integrator; the benchmark's is implicitfast "
                             "(default: euler)")
    parser.add_argument("--domain", type=Path, default=None,
                        help="summary.json of `rh2-sim domain`: draw within the intersection "
                             "of its controllers' domains (default: the paper's Table 2)")
    add_study_execution(parser, "runs/montecarlo-<timestamp>")
    add_no_progress(parser)


def _distribution(path: Path | None):
    from rh2_sim.studies.domain_io import bounds_from_domain_summary
    from rh2_sim.studies.robustness.sampling import McDistribution

    return McDistribution() if path is None else McDistribution(
        bounds=bounds_from_domain_summary(path))


def run(args: argparse.Namespace) -> int:
    from rh2_sim.commands.options import controller_names
    from rh2_sim.errors import ConfigError
    from rh2_sim.memory import check_fits, format_seconds
    from rh2_sim.progress import progress_enabled
    from rh2_sim.provenance import provenance
    from rh2_sim.simulation.recording import Recording
    from rh2_sim.studies.executor import open_executor
    from rh2_sim.studies.joint_case_setup import controller_setup
    from rh2_sim.studies.robustness.montecarlo import run_montecarlo
    from rh2_sim.studies.robustness.study import McStudy
    from rh2_sim.studies.scenario import load_scenario

    if args.resume and args.out is None:
        raise ConfigError("--resume needs the --out directory of the interrupted study")
    scenario = load_scenario(args.scenario)
    names = controller_names(args.controllers)
    gains, model, notes = controller_setup(scenario, names)
    study = McStudy(
        samples=args.samples, seed=args.seed, controllers=names, batch_size=args.batch_size,
        bus=scenario.bus,
        pre_roll_s=scenario.pre_roll_s if args.pre_roll is None else args.pre_roll,
        duration_s=scenario.duration_s if args.duration is None else args.duration,
        distribution=_distribution(args.domain), gains=gains, pidff_model=model,
        valid_j_tot=args.valid_j_tot,
        **({} if args.physics_step is None else {"physics_step_s": args.physics_step}),
        **({} if args.integrator is None else {"integrator": args.integrator}))
    if args.scheduler is None:  # local processes: a batch per worker at a time
        per_batch = Recording.bytes_for((study.pre_roll_s + study.duration_s) / study.bus.cycle_s,
                                        len(names) * min(study.batch_size, study.samples))
        check_fits(f"montecarlo --duration {format_seconds(study.duration_s)} s",
                   per_batch * min(study.n_batches, args.workers or (os.cpu_count() or 1)))
    out = args.out or Path("runs") / f"montecarlo-{time.strftime('%Y%m%d-%H%M%S')}"
    print("; ".join(notes))
    start = time.perf_counter()
    with open_executor(args.scheduler, args.workers) as ex:
        summary = run_montecarlo(study, out, ex, resume=args.resume,
                                 provenance=provenance(getattr(args, "argv", None)),
                                 progress=progress_enabled(args.no_progress))
    wall = time.perf_counter() - start
    print(json.dumps(summary["controllers"], indent=2))
    print(f"{study.samples} samples x {len(names)} controllers in {wall:.1f} s "
          f"({study.physics_step_s * 1e3:g} ms physics step, {study.integrator}) -> {out}")
    return 0
