"""Where a stabilized walk's control tick goes: cProfile of the closed loop of a walk
(default ``gaits/walk_forward.toml``, stabilizer on, the first ``--stop`` seconds), per
tick [µs] of CPU time by part, and the stabilizer's update timed alone (CPU time, no profiler).

    python scripts/profile_stabilizer.py [--stop 3.0] [scenario]

cProfile adds a fixed cost per Python call, so its split over-weights Python-heavy parts;
the un-profiled CPU time per tick of the update is the figure to compare.
"""

from __future__ import annotations

import argparse
import cProfile
import pstats
import time

from rh2_sim.planning import load_scenario, plan_gait
from rh2_sim.walk import WalkConfig, run_walk

PARTS = (  # label, (file suffix, function name)
    ("closed loop (run_closed_loop)", ("simulation/loop.py", "run_closed_loop")),
    ("  MuJoCo steps (Plant.step)", ("plant/plant.py", "step")),
    ("  controller step", ("control/ipid.py", "step")),
    ("  stabilizer update", ("balance/stabilizer.py", "update")),
    ("    sensor reading (noise, CoP)", ("walk/sensors.py", "read")),
    ("    sensor reading + noise (old)", ("balance/stabilizer.py", "_read")),
    ("    F/T centre of pressure", ("walk/sensors.py", "foot_cop")),
    ("    estimate", ("balance/estimator.py", "estimate")),
    ("    estimate (fused)", ("balance/estimator.py", "estimate_tick")),
    ("    law", ("balance/law.py", "step")),
    ("  sensor channel (record, incl. read)", ("walk/sensors.py", "record")),
)


def _timed(cls, name: str):
    """Wrap method ``name`` of ``cls`` to accumulate its CPU time [s] and calls in a list:
    (original, wrapper, [seconds, calls])."""
    original = getattr(cls, name)
    spent = [0.0, 0]

    def timed(self, *args):
        t0 = time.thread_time()
        original(self, *args)
        spent[0] += time.thread_time() - t0
        spent[1] += 1

    return original, timed, spent


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--stop", type=float, default=3.0, help="simulated time [s]")
    parser.add_argument("--repeat", type=int, default=3, help="un-profiled timing runs")
    parser.add_argument("scenario", nargs="?", default="gaits/walk_forward.toml")
    args = parser.parse_args()
    from rh2_sim.balance.stabilizer import Stabilizer

    scenario = load_scenario(args.scenario)
    plan = plan_gait(scenario)
    config = WalkConfig(scenario=scenario, stabilizer=True)
    run_walk(config, plan, stop_s=args.stop)  # warm
    prof = cProfile.Profile(time.thread_time)  # CPU time: the machine may be shared
    prof.enable()
    result = run_walk(config, plan, stop_s=args.stop)
    prof.disable()
    n_tick = result.time_s.size
    stats = pstats.Stats(prof).stats
    print(f"cProfile, {args.scenario}, {n_tick} ticks ({args.stop:g} s): per tick [us]")
    for label, (suffix, name) in PARTS:
        cum = sum(v[3] for k, v in stats.items() if k[0].endswith(suffix) and k[2] == name)
        if cum:
            print(f"  {label:<36} {1e6 * cum / n_tick:8.1f}")
    import rh2_sim.walk.run as walk_run
    from rh2_sim.plant.plant import Plant

    original, timed, spent = _timed(Stabilizer, "update")
    step, timed_step, stepped = _timed(Plant, "step")
    closed_loop = walk_run.run_closed_loop
    per_tick, physics, loop = [], [], []

    def timed_loop(*a, **kw):
        t0 = time.thread_time()
        out = closed_loop(*a, **kw)
        loop.append((time.thread_time() - t0) / out[0].time_s.size)
        return out

    Stabilizer.update, walk_run.run_closed_loop, Plant.step = timed, timed_loop, timed_step
    try:
        for _ in range(args.repeat):
            spent[:], stepped[:] = [0.0, 0], [0.0, 0]
            run_walk(config, plan, stop_s=args.stop)
            per_tick.append(spent[0] / spent[1])
            physics.append(stepped[0] / stepped[1])
    finally:
        Stabilizer.update, walk_run.run_closed_loop, Plant.step = original, closed_loop, step

    def median(v):
        return sorted(v)[len(v) // 2]

    ratio = [u / p for u, p in zip(per_tick, physics, strict=True)]
    print(f"no profiler, CPU time per tick [us], median of {args.repeat}: stabilizer update "
          f"{1e6 * median(per_tick):.1f} (all: " + ", ".join(f"{1e6 * v:.1f}" for v in per_tick)
          + f"); the tick's MuJoCo steps {1e6 * median(physics):.1f}; the closed loop "
          f"{1e6 * median(loop):.1f}")
    print(f"stabilizer update / the tick's MuJoCo steps (same runs): median {median(ratio):.2f}"
          " (all: " + ", ".join(f"{r:.2f}" for r in ratio) + ")")

if __name__ == "__main__":
    main()
