"""Benchmark the Monte Carlo study: wall time, samples/s, peak memory, vs one at a time.

Runs ``rh2-sim montecarlo``'s study (batched, vectorised, all cores) and, in the same
process afterwards, the same simulation one sample and one controller at a time
(``--baseline-samples`` samples, single process) for the ratio. Peak memory is the largest
sum of resident set sizes of this process and its worker processes, polled every 0.2 s.

    python scripts/bench_montecarlo.py [--samples 1000] [--duration S] [--pre-roll S]
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
import threading
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from process_tree import tree_memory  # noqa: E402


def _tree_rss_bytes(pid: int) -> int:
    return tree_memory(pid)["rss_bytes"]


class _PeakMemory(threading.Thread):
    def __init__(self):
        super().__init__(daemon=True)
        self.peak, self.stop = 0, threading.Event()

    def run(self):
        while not self.stop.wait(0.2):
            self.peak = max(self.peak, _tree_rss_bytes(os.getpid()))


def main() -> None:
    from rh2_sim.studies.executor import open_executor
    from rh2_sim.studies.gains import build_controllers
    from rh2_sim.studies.joint_case import Case, make_case
    from rh2_sim.studies.joint_case_batch import simulate_cases
    from rh2_sim.studies.joint_case_setup import controller_setup
    from rh2_sim.studies.robustness.montecarlo import run_montecarlo
    from rh2_sim.studies.robustness.sampling import draw_sample
    from rh2_sim.studies.robustness.study import McStudy
    from rh2_sim.studies.scenario import load_scenario

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--samples", type=int, default=1000)
    ap.add_argument("--controllers", default="pidff,ipid")
    ap.add_argument("--scenario", default="feasible")
    ap.add_argument("--duration", type=float, default=None)
    ap.add_argument("--pre-roll", type=float, default=None)
    ap.add_argument("--batch-size", type=int, default=100)
    ap.add_argument("--physics-step", type=float, default=None, metavar="S",
                    help="MuJoCo step [s] (default: the study's)")
    ap.add_argument("--integrator", default=None, help="MuJoCo integrator (default: the study's)")
    ap.add_argument("--workers", type=int, default=None)
    ap.add_argument("--baseline-samples", type=int, default=4)
    ap.add_argument("--out", type=Path, default=None, help="keep the study here")
    args = ap.parse_args()

    scenario = load_scenario(args.scenario)
    names = tuple(args.controllers.split(","))
    gains, model, notes = controller_setup(scenario, names)
    study = McStudy(samples=args.samples, controllers=names, batch_size=args.batch_size,
                    bus=scenario.bus,
                    pre_roll_s=scenario.pre_roll_s if args.pre_roll is None else args.pre_roll,
                    duration_s=scenario.duration_s if args.duration is None else args.duration,
                    gains=gains, pidff_model=model,
                    **({} if args.physics_step is None else {"physics_step_s": args.physics_step}),
                    **({} if args.integrator is None else {"integrator": args.integrator}))
    out = args.out or Path(tempfile.mkdtemp()) / "mc"
    mem = _PeakMemory()
    mem.start()
    t0 = time.perf_counter()
    with open_executor(workers=args.workers) as ex:
        summary = run_montecarlo(study, out, ex, progress=False)
    wall = time.perf_counter() - t0
    mem.stop.set()
    mem.join()

    base = Case(bus=study.bus)
    t1 = time.perf_counter()
    for i in range(args.baseline_samples):
        values, seed = draw_sample(study.seed, i, study.distribution)
        for ctrl in build_controllers(names, gains, model):
            simulate_cases([make_case(values, base, study.physics_step_s)], [ctrl], [seed],
                           pre_roll_s=study.pre_roll_s, duration_s=study.duration_s,
                           physics_step_s=study.physics_step_s, integrator=study.integrator)
    base_wall = time.perf_counter() - t1
    rate = study.samples / wall
    base_rate = args.baseline_samples / base_wall
    print(json.dumps({
        "notes": notes, "samples": study.samples, "controllers": list(names),
        "simulated_s_per_run": study.pre_roll_s + study.duration_s,
        "batch_size": study.batch_size, "physics_step_s": study.physics_step_s,
        "integrator": study.integrator,
        "workers": args.workers or os.cpu_count(),
        "wall_s": round(wall, 1), "samples_per_s": round(rate, 2),
        "one_at_a_time_samples_per_s": round(base_rate, 3),
        "speedup_vs_one_at_a_time": round(rate / base_rate, 1),
        "peak_memory_gb": round(mem.peak / 1e9, 2),
        "summary": summary["controllers"], "out": str(out),
    }, indent=2))


if __name__ == "__main__":
    main()
