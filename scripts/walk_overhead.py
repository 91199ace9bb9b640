"""The closed loop's own cost per tick against its MuJoCo steps, the step and the walks in
one session: (closed loop − its ``Plant.step`` calls) / its ``Plant.step`` calls, CPU time.

    python scripts/walk_overhead.py [--stop 4.0] [--repeat 5] [gait ...]

Default gaits: ``acyclic_step`` (the paper's step, stabilizer off), ``walk_forward`` and
``turn_left`` (stabilizer on), each with its scenario's defaults, run alternately
``--repeat`` times for the first ``--stop`` seconds. Both terms come from the same runs,
so the ratio moves less with the machine's load than whole-run ratios against a separate
bare-MuJoCo run (``scripts/bench_walk.py``); the walk's cost per simulated second is the
step's where its ratio is.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

import rh2_sim.walk.run as walk_run
from rh2_sim.planning import load_scenario, plan_gait
from rh2_sim.plant.plant import Plant
from rh2_sim.walk import WalkConfig, run_walk


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--stop", type=float, default=4.0, help="simulated time [s]")
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("gaits", nargs="*", default=["acyclic_step", "walk_forward",
                                                     "turn_left"])
    args = parser.parse_args()
    runs = {}
    for g in args.gaits:
        scenario = load_scenario(g if g.endswith(".toml") else f"gaits/{g}.toml")
        runs[g] = (WalkConfig(scenario=scenario), plan_gait(scenario))
    step, loop = Plant.step, walk_run.run_closed_loop
    physics_s, loop_s = [0.0], [0.0]

    def timed_step(self, *a):
        t0 = time.thread_time()
        out = step(self, *a)
        physics_s[0] += time.thread_time() - t0
        return out

    def timed_loop(*a, **kw):
        t0 = time.thread_time()
        out = loop(*a, **kw)
        loop_s[0] += time.thread_time() - t0
        return out

    ratios: dict[str, list[float]] = {g: [] for g in args.gaits}
    per_tick: dict[str, list[tuple[float, float]]] = {g: [] for g in args.gaits}
    Plant.step, walk_run.run_closed_loop = timed_step, timed_loop
    try:
        for g in args.gaits:  # warm
            run_walk(*runs[g], stop_s=min(1.0, args.stop))
        for _ in range(args.repeat):
            for g in args.gaits:
                physics_s[0] = loop_s[0] = 0.0
                n = run_walk(*runs[g], stop_s=args.stop).time_s.size
                ratios[g].append((loop_s[0] - physics_s[0]) / physics_s[0])
                per_tick[g].append((1e6 * (loop_s[0] - physics_s[0]) / n, 1e6 * physics_s[0] / n))
    finally:
        Plant.step, walk_run.run_closed_loop = step, loop
    print(f"per tick, CPU, {args.repeat} runs of {args.stop:g} s each (medians):")
    for g in args.gaits:
        own, physics = np.median(np.array(per_tick[g]), axis=0)
        r = ratios[g]
        print(f"  {g:<14} stabilizer {'on ' if runs[g][0].stabilizer_enabled else 'off'}: "
              f"loop less mj_step {own:6.1f} us, mj_step {physics:6.1f} us, ratio "
              f"{np.median(r):.3f} (all: " + ", ".join(f"{x:.3f}" for x in r) + ")")


if __name__ == "__main__":
    main()
