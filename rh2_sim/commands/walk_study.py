"""``rh2-sim walk-study``: many walks of one scenario, each with its own draw of actuator,
bus and robot parameters (issue 14), batched; or ``--replay RUN_DIR INDEX``: one walk of a
finished study as a ``rh2-sim walk`` run directory."""

from __future__ import annotations

import argparse
import json
import os
import time
from pathlib import Path
from typing import Any

from rh2_sim.commands.options import (
    add_controllers,
    add_no_progress,
    add_scenario,
    add_study_execution,
)

__all__ = ["add_arguments", "run"]

DEFAULT_SCENARIO = Path("gaits/acyclic_step.toml")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_scenario(parser, DEFAULT_SCENARIO, "scenario TOML file or shipped scenario name",
                 positional=True)
    add_controllers(parser, "ipid")
    parser.add_argument("--samples", type=int, default=1000,
                        help="number of walks (default: 1000)")
    parser.add_argument("--seed", type=int, default=0, help="master seed (default: 0)")
    parser.add_argument("--spread-percent", type=float, default=None, metavar="P",
                        help="uniform ±P %% on every drawn factor (default: Table 2's "
                             "spreads, as montecarlo)")
    parser.add_argument("--push-n", default=None, metavar="MIN,MAX",
                        help="a lateral push of MIN..MAX N on the trunk at a random time of "
                             "single support (default: none)")
    parser.add_argument("--batch-size", type=int, default=16,
                        help="walks simulated together, per controller (default: 16)")
    parser.add_argument("--threads", type=int, default=1,
                        help="native threads stepping a batch's physics (default: 1)")
    parser.add_argument("--duration", type=float, default=None, metavar="S",
                        help="simulate at most S seconds per walk (default: the whole plan)")
    add_study_execution(parser, "runs/walk-study-<timestamp>")
    parser.add_argument("--replay", nargs=2, default=None, metavar=("RUN_DIR", "INDEX"),
                        help="simulate walk INDEX of the finished study RUN_DIR alone into a "
                             "walk run directory (--out), with figures")
    parser.add_argument("--rerun", type=Path, default=None, metavar="FILE.rrd",
                        help="with --replay: also write the first controller's Rerun "
                             "recording")
    add_no_progress(parser)


def _push_range(text: str | None) -> tuple[float, float] | None:
    from rh2_sim.errors import ConfigError

    if text is None:
        return None
    parts = text.split(",")
    try:
        lo, hi = (float(p) for p in parts)
    except ValueError:
        raise ConfigError(f"--push-n {text!r} is invalid; allowed: MIN,MAX in N with "
                          f"0 <= MIN <= MAX (e.g. 20,60)") from None
    return lo, hi


def _study(args: argparse.Namespace, scenario, path: str):
    from rh2_sim.commands.options import controller_names
    from rh2_sim.errors import ConfigError
    from rh2_sim.studies.walk_study import WalkDistribution, WalkStudy

    if args.spread_percent is not None and not 0 <= args.spread_percent < 100:
        raise ConfigError(f"--spread-percent {args.spread_percent!r} is invalid; allowed: a "
                          f"number in [0, 100)")
    dist = WalkDistribution(spread_percent=args.spread_percent,
                            push_n=_push_range(args.push_n))
    return WalkStudy(scenario=scenario, samples=args.samples, seed=args.seed,
                     controllers=controller_names(args.controllers),
                     batch_size=args.batch_size, distribution=dist, threads=args.threads,
                     max_duration_s=args.duration, scenario_path=path)


def run(args: argparse.Namespace) -> int:
    from rh2_sim.commands.options import scenario_arg
    from rh2_sim.errors import ConfigError
    from rh2_sim.planning import load_scenario
    from rh2_sim.planning.scenario_loader import resolve_scenario_path
    from rh2_sim.progress import progress_enabled
    from rh2_sim.provenance import provenance
    from rh2_sim.studies.executor import open_executor
    from rh2_sim.studies.walk_study import run_walk_study

    if args.replay is not None:
        return _replay(args)
    if args.rerun is not None:
        raise ConfigError("--rerun goes with --replay RUN_DIR INDEX")
    if args.resume and args.out is None:
        raise ConfigError("--resume needs the --out directory of the interrupted study")
    if args.workers is not None and args.workers < 1:
        raise ConfigError(f"--workers {args.workers!r} is invalid; allowed: an integer >= 1")
    path = resolve_scenario_path(Path(scenario_arg(args)))
    scenario = load_scenario(path)
    study = _study(args, scenario, str(path))
    from rh2_sim.robot.registry import robot_entry

    if scenario.faults.bus_faults(robot_entry(scenario.robot.name).joint_names).any:
        raise ConfigError(f"scenario {scenario.name!r} has bus faults; the walk study's "
                          f"batched walks do not simulate them")
    from rh2_sim.memory import check_fits
    from rh2_sim.walk.config import WalkConfig
    from rh2_sim.walk.run import walk_recording_bytes

    if args.scheduler is None:  # local processes: a batch per worker at a time
        in_flight = min(study.n_batches, args.workers or (os.cpu_count() or 1))
        per_batch = walk_recording_bytes(WalkConfig(scenario=scenario,
                                                    controller=study.controllers[0]),
                                         min(study.batch_size, study.samples))
        check_fits(f"walk-study --batch-size {study.batch_size}", per_batch * in_flight,
                   at_least=True)
    out = args.out or Path("runs") / f"walk-study-{time.strftime('%Y%m%d-%H%M%S')}"
    start = time.perf_counter()
    with open_executor(args.scheduler, args.workers) as ex:
        summary = run_walk_study(study, out, ex, resume=args.resume,
                                 provenance=provenance(getattr(args, "argv", None)),
                                 progress=progress_enabled(args.no_progress))
    wall = time.perf_counter() - start
    print(json.dumps({c: {k: v for k, v in s.items() if k != "rank_correlation_worst_ankle"}
                      for c, s in summary["controllers"].items()}, indent=2))
    print(f"{study.samples} walks x {len(study.controllers)} controllers in {wall:.1f} s "
          f"({args.workers or os.cpu_count()} workers) -> {out}")
    return 0


def _replay(args: argparse.Namespace) -> int:
    """One walk of a finished study, alone, into a walk run directory."""
    from rh2_sim.commands.walk import EXIT_FELL
    from rh2_sim.errors import ConfigError
    from rh2_sim.planning import load_scenario
    from rh2_sim.provenance import provenance
    from rh2_sim.run_directory import check_destination, default_run_dir
    from rh2_sim.studies.walk_study import WalkDistribution, WalkStudy
    from rh2_sim.studies.walk_study.study import study_plan, walk_configs
    from rh2_sim.walk import run_walk
    from rh2_sim.walk.metrics import summarize
    from rh2_sim.walk.outputs import write_run_dir
    from rh2_sim.walk.report import print_walk

    run_dir, index_text = Path(args.replay[0]), args.replay[1]
    summary_path, manifest_path = run_dir / "summary.json", run_dir / "manifest.json"
    if not summary_path.is_file() or not manifest_path.is_file():
        raise ConfigError(f"--replay {str(run_dir)!r} is no finished walk study (it needs "
                          f"summary.json and manifest.json)")
    try:
        index = int(index_text)
    except ValueError:
        raise ConfigError(f"--replay INDEX {index_text!r} is invalid; allowed: an integer "
                          f">= 0") from None
    manifest = json.loads(manifest_path.read_text("utf-8"))
    summary = json.loads(summary_path.read_text("utf-8"))
    if not 0 <= index < manifest["samples"]:
        raise ConfigError(f"--replay INDEX {index} is invalid; allowed: 0 .. "
                          f"{manifest['samples'] - 1} (the study's walks)")
    path = summary.get("scenario_path")
    if not path or not Path(path).is_file():
        raise ConfigError(f"--replay: the study's scenario file {path!r} is not there")
    scenario = load_scenario(path)
    dist = manifest["distribution"]
    values: dict[str, Any] = {k: tuple(v) if isinstance(v, list) else v
                              for k, v in dist.items()}
    dist = WalkDistribution(**values)
    study = WalkStudy(scenario=scenario, samples=manifest["samples"], seed=manifest["seed"],
                      controllers=tuple(manifest["controllers"]),
                      batch_size=manifest["batch_size"], distribution=dist,
                      max_duration_s=manifest["max_duration_s"])
    if study.manifest() != manifest:
        raise ConfigError(f"--replay: scenario {path!r} changed since the study ran; its "
                          f"walks cannot be reproduced from it")
    out = check_destination(args.out or default_run_dir("walk", f"{scenario.name}-{index}"))
    plan = study_plan(study)
    results = {}
    for name in study.controllers:
        config, draw = walk_configs(study, index, name, plan)
        # the whole walk, as `rh2-sim walk` (a study shortened by --duration recorded a
        # prefix of it: the first ticks are the same)
        result = run_walk(config, plan, drive_scales=draw.drive_scales)
        s = {**summarize(result),
             "walk_study_draw": {"study": str(run_dir), "index": index,
                                 "values": draw.values()}}
        results[name] = (result, s)
        print_walk(s)
    write_run_dir(out, results, None, provenance(getattr(args, "argv", None)))
    if args.rerun is not None:
        from rh2_sim.walk.rerun_log import save_rerun

        save_rerun(results[study.controllers[0]][0], args.rerun)
        print(f"rerun recording ({study.controllers[0]}) -> {args.rerun}")
    print(f"walk {index} of {str(run_dir)!r} -> {out}")
    return EXIT_FELL if any(s["fell"] or s["diverged"] for _, s in results.values()) else 0
