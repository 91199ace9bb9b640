"""``rh2-sim walk``: the closed-loop humanoid step (paper Sec. 5.2) into a run directory."""

from __future__ import annotations

import argparse
import time
from pathlib import Path

__all__ = ["add_arguments", "run"]

DEFAULT_SCENARIO = Path("gaits/acyclic_step.toml")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("scenario", nargs="?", type=Path, default=DEFAULT_SCENARIO,
                        help=f"scenario TOML file (default: {DEFAULT_SCENARIO})")
    parser.add_argument("--controller", default="ipid",
                        help="joint controller: pid, hlpid, pidff, ipid, ipid2, adrc, or all "
                             "(default: ipid, as the paper)")
    parser.add_argument("--seed", type=int, default=None,
                        help="encoder-noise seed (default: the scenario's)")
    parser.add_argument("--gains", type=Path, default=None, metavar="FILE.toml",
                        help="per-joint gains file (default: models/<robot>/gains.toml)")
    parser.add_argument("--physics-step", type=float, default=0.0002, metavar="S",
                        help="MuJoCo time step [s] (default: 0.0002)")
    parser.add_argument("--out", type=Path, default=None,
                        help="run directory (default: runs/walk-<scenario>-<timestamp>)")
    parser.add_argument("--rerun", type=Path, default=None, metavar="FILE.rrd",
                        help="also record the run for Rerun (open with `rh2-sim view`)")


def _check_rerun_path(path: Path | None) -> None:
    from rh2_sim.errors import ConfigError
    from rh2_sim.rundir import check_parent_writable

    if path is not None:
        if path.is_dir():
            raise ConfigError(f"--rerun {str(path)!r} is a directory; give a FILE.rrd")
        check_parent_writable(path, "Rerun recording")


def run(args: argparse.Namespace) -> int:
    import sys

    from rh2_sim.control import CONTROLLER_NAMES
    from rh2_sim.errors import ConfigError
    from rh2_sim.planning import load_scenario, plan_gait
    from rh2_sim.planning.scenario_loader import resolve_scenario_path
    from rh2_sim.rundir import check_destination
    from rh2_sim.walk import WalkConfig, load_leg_gains, run_walk
    from rh2_sim.walk.metrics import summarize
    from rh2_sim.walk.report import print_comparison, print_walk
    from rh2_sim.walk.rundir import write_run_dir

    scenario = load_scenario(resolve_scenario_path(args.scenario))
    names = CONTROLLER_NAMES if args.controller == "all" else (args.controller,)
    # every input is checked before the (slow) planning and simulation
    if args.gains is not None and not args.gains.is_file():
        raise ConfigError(f"--gains: no gains file {str(args.gains)!r}")
    configs = {name: WalkConfig(scenario=scenario, controller=name, noise_seed=args.seed,
                                physics_step_s=args.physics_step, gains_path=args.gains)
               for name in names}
    for config in configs.values():  # the whole gains file, strictly (rh2_sim.gains_file)
        load_leg_gains(config.controller, config.gains_path)
    stamp = time.strftime("%Y%m%d-%H%M%S")
    out = check_destination(args.out or Path("runs") / f"walk-{scenario.name}-{stamp}")
    _check_rerun_path(args.rerun)
    plan = plan_gait(scenario)
    results = {}
    for name, config in configs.items():
        result = run_walk(config, plan)
        summary = summarize(result)
        results[name] = (result, summary)
        print_walk(summary)
    comparison = None
    if len(names) > 1:
        comparison = {n: {"fell": s["fell"], "joints": s["joints"], "foot": s["foot"]}
                      for n, (_, s) in results.items()}
        print_comparison({n: s for n, (_, s) in results.items()})
    write_run_dir(out, results, comparison)
    if args.rerun is not None:
        from rh2_sim.walk.rerun_log import save_rerun

        save_rerun(results[names[0]][0], args.rerun)
        print(f"rerun recording ({names[0]}) -> {args.rerun}")
    print(f"run directory -> {out}")
    if len(names) == 1:
        s = results[names[0]][1]
        if s["diverged"] or s["fell"]:
            what = s["divergence"]["message"] if s["diverged"] else s["fall"]["message"]
            print(f"rh2-sim walk: {names[0]}: {what}", file=sys.stderr)
            return 1
    return 0
