"""``rh2-sim walk``: the closed-loop humanoid step (paper Sec. 5.2) into a run directory.

Exit status 0 when every requested controller walked, :data:`EXIT_FELL` when one fell or
diverged (its run is still written, marked ``"fell"``/``"diverged"`` in its summary and in
``comparison.json``), 2 for a bad input (nothing written).
"""

from __future__ import annotations

import argparse
from pathlib import Path

from rh2_sim.commands.options import (
    add_controllers,
    add_no_progress,
    add_scenario,
    add_thermal_arguments,
)
from rh2_sim.physics_steps import WALK_PHYSICS_STEP_S

__all__ = ["add_arguments", "run", "EXIT_FELL"]

DEFAULT_SCENARIO = Path("gaits/acyclic_step.toml")
EXIT_FELL = 3
"""Exit status when a requested run fell or diverged (results written)."""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.epilog = (f"exit status: 0 all walked, {EXIT_FELL} a controller fell or diverged "
                     "(its run is written and marked), 2 bad input (nothing written)")
    add_scenario(parser, DEFAULT_SCENARIO, "scenario TOML file or shipped scenario name",
                 positional=True)
    add_controllers(parser, None, note="ipid as the paper",
                    default_text="the scenario's closed_loop.controller")
    parser.add_argument("--seed", type=int, default=None,
                        help="encoder-noise seed (default: the scenario's)")
    parser.add_argument("--gains", type=Path, default=None, metavar="FILE.toml",
                        help="per-joint gains file (default: models/<robot>/gains.toml)")
    parser.add_argument("--physics-step", type=float, default=WALK_PHYSICS_STEP_S, metavar="S",
                        help=f"MuJoCo time step [s] (default: {WALK_PHYSICS_STEP_S:g})")
    parser.add_argument("--out", type=Path, default=None, metavar="DIR",
                        help="run directory (default: runs/walk-<scenario>-<timestamp>)")
    parser.add_argument("--rerun", type=Path, default=None, metavar="FILE.rrd",
                        help="also record the first controller's run for Rerun, open it with "
                             "`rh2-sim view` (default: none)")
    add_thermal_arguments(parser)
    parser.add_argument("--stabilizer", choices=("on", "off"), default=None,
                        help="balance stabilizer on measured state (default: the scenario's "
                             "[stabilizer] enabled; on for a walk, off for the paper's "
                             "[step])")
    add_no_progress(parser)


def _check_rerun_path(path: Path | None) -> None:
    from rh2_sim.errors import ConfigError
    from rh2_sim.run_directory import check_parent_writable

    if path is None:
        return
    if path.is_dir():
        raise ConfigError(f"--rerun {str(path)!r} is a directory; give a FILE.rrd")
    if path.suffix != ".rrd":
        raise ConfigError(f"--rerun {str(path)!r} is invalid; allowed: a FILE.rrd (what "
                          f"`rh2-sim view` opens)")
    check_parent_writable(path, "Rerun recording")
    if not path.absolute().parent.is_dir():
        raise ConfigError(f"--rerun {str(path)!r}: directory {str(path.parent)!r} does not "
                          f"exist; create it or choose another FILE.rrd")


def _stabilizer_switch(value: str | None) -> bool | None:
    """``--stabilizer on|off`` → True/False; not given → None (the scenario's)."""
    return None if value is None else value == "on"


def _ticker(bar, task):
    """``on_tick(k, t)`` moving ``bar`` to the simulated time every 50 ticks."""
    def on_tick(k: int, t_s: float) -> None:
        if k % 50 == 0:
            bar.update(task, completed=t_s)
    return on_tick


def run(args: argparse.Namespace) -> int:
    import sys

    from rh2_sim.commands.options import controller_names, scenario_arg, thermal_conditions
    from rh2_sim.errors import ConfigError
    from rh2_sim.memory import check_fits, format_seconds
    from rh2_sim.planning import load_scenario, plan_gait
    from rh2_sim.planning.scenario_loader import resolve_scenario_path
    from rh2_sim.progress import progress_bar, progress_enabled
    from rh2_sim.provenance import provenance
    from rh2_sim.run_directory import check_destination, default_run_dir
    from rh2_sim.walk import WalkConfig, load_leg_gains, run_walk
    from rh2_sim.walk.metrics import summarize
    from rh2_sim.walk.outputs import write_run_dir
    from rh2_sim.walk.report import print_comparison, print_walk
    from rh2_sim.walk.run import walk_recording_bytes
    from rh2_sim.walk.thermal import print_thermal

    scenario = load_scenario(resolve_scenario_path(Path(scenario_arg(args))))
    names = controller_names(args.controllers or scenario.closed_loop.controller)
    # every input is checked before the (slow) planning and simulation
    if args.gains is not None and not args.gains.is_file():
        raise ConfigError(f"--gains: no gains file {str(args.gains)!r}")
    thermal = thermal_conditions(args)
    configs = {name: WalkConfig(scenario=scenario, controller=name, noise_seed=args.seed,
                                physics_step_s=args.physics_step, gains_path=args.gains,
                                thermal=thermal,
                                stabilizer=_stabilizer_switch(getattr(args, "stabilizer",
                                                                      None)))
               for name in names}
    for config in configs.values():  # the whole gains file, strictly (rh2_sim.gains_file)
        assert config.gains_path is not None  # WalkConfig.__post_init__ resolves it
        load_leg_gains(config.controller, config.gains_path)
    first = next(iter(configs.values()))
    check_fits(f"walk scenario {scenario.name!r} ({format_seconds(first.duration_s)} s "
               f"simulated, {len(names)} run{'s' * (len(names) > 1)})",
               walk_recording_bytes(first, len(names)), at_least=True)
    out = check_destination(args.out or default_run_dir("walk", scenario.name))
    _check_rerun_path(args.rerun)
    prov = provenance(getattr(args, "argv", None))
    plan = plan_gait(scenario)
    results = {}
    for name, config in configs.items():
        bar, task = progress_bar(f"walk {name}", config.duration_s, unit="s", transient=True,
                                 enabled=progress_enabled(args.no_progress))
        with bar:
            result = run_walk(config, plan, on_tick=_ticker(bar, task))
        summary = summarize(result)
        results[name] = (result, summary)
        print_walk(summary)
        print_thermal(summary)
    comparison = None
    if len(names) > 1:
        comparison = {n: {"fell": s["fell"], "diverged": s["diverged"], "joints": s["joints"],
                          "foot": s["foot"]} for n, (_, s) in results.items()}
        print_comparison({n: s for n, (_, s) in results.items()})
    write_run_dir(out, results, comparison, prov)
    if args.rerun is not None:
        from rh2_sim.walk.rerun_log import save_rerun

        save_rerun(results[names[0]][0], args.rerun)
        print(f"rerun recording ({names[0]}) -> {args.rerun}")
    print(f"run directory -> {out}")
    fallen = [(n, s) for n, (_, s) in results.items() if s["diverged"] or s["fell"]]
    for n, s in fallen:
        what = s["divergence"]["message"] if s["diverged"] else s["fall"]["message"]
        print(f"rh2-sim walk: {n}: {what}", file=sys.stderr)
    return EXIT_FELL if fallen else 0
