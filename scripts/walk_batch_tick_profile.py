"""Per-tick cost of a batch of walks' closed loop, by part (CPU milliseconds per tick).

    python scripts/walk_batch_tick_profile.py [--walks 32] [--stop-s 0.6] [--threads 1]
                                              [--repeats 3] [--python]

Runs ``--walks`` paper steps with their own draws (``scripts/bench.py``'s walk_batch
draws) through :func:`rh2_sim.walk.batch.run_walk_batch` for ``--stop-s`` simulated
seconds, with each part of the tick wrapped by a CPU timer of its thread
(``time.thread_time``, main thread; the stepping threads' own time is not counted):
the stepper's ``send`` and ``advance`` (on one thread: the physics and, on the compiled
path, each member's gather and body recording), the joint recorder, the members' body and
sensor recorders, and the rest of the loop (the fall check, the per-tick bookkeeping);
and bare ``mj_step`` on the same models for the same ticks. Prints, for the fastest
repeat, each part's CPU ms per tick (all walks). ``--python``: the Python paths
(``RH2_SIM_NATIVE=0``'s, without the compiled per-member work). Not a test: the numbers
depend on the machine and its load.
"""

from __future__ import annotations

import argparse
import collections
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "scripts"))


def _wrap(cls, name: str, label: str, totals: dict) -> None:
    original = getattr(cls, name)

    def timed(*args, **kwargs):
        t = time.thread_time()
        try:
            return original(*args, **kwargs)
        finally:
            totals[label] += time.thread_time() - t

    setattr(cls, name, timed)


def profile(walks: int, stop_s: float, threads: int, repeats: int) -> dict[str, float]:
    import bench  # scripts/bench.py: the draws and bare MuJoCo on the batch's models

    import rh2_sim.simulation.batch_stepper as batch_stepper
    import rh2_sim.walk.batch as batch
    import rh2_sim.walk.bodies as bodies
    import rh2_sim.walk.sensors as sensors

    scenario, plan = bench._plan()
    configs = bench._walk_batch_configs(scenario, walks)
    totals: dict[str, float] = collections.defaultdict(float)
    parts = ((batch_stepper.BatchStepper, "send", "send (bus, controller, law, controls)"),
             (batch_stepper.BatchStepper, "advance", "advance (physics; compiled: + gather, "
                                                     "bodies)"),
             (batch.BatchJointRecorder, "record", "joint recorder"),
             (bodies.BodyRecorder, "record", "body recorders (main thread)"),
             (sensors.SensorRecorder, "record", "sensor recorders"))
    for cls, name, label in parts:
        _wrap(cls, name, label, totals)
    best: dict[str, float] | None = None
    for _ in range(repeats):
        totals.clear()
        stamp: list[float] = []

        def first_tick(k: int, t: float, stamp: list[float] = stamp) -> None:
            if k == 0:
                stamp.append(time.thread_time())

        results = batch.run_walk_batch(configs, plan, threads=threads, stop_s=stop_s,
                                       on_tick=first_tick)
        ticks = results[0].joints.time_s.size
        loop = time.thread_time() - stamp[0]
        _, bare_cpu = bench._bare_batch(results, plan, threads)
        row = {label: totals[label] / ticks * 1e3 for _, _, label in parts}
        row["rest of the loop"] = loop / ticks * 1e3 - sum(row.values())
        row["closed loop (main thread)"] = loop / ticks * 1e3
        row["bare mj_step, same models and ticks (process CPU)"] = bare_cpu / ticks * 1e3
        if best is None or row["closed loop (main thread)"] < best["closed loop (main thread)"]:
            best = row
    assert best is not None
    return best


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--walks", type=int, default=32)
    ap.add_argument("--stop-s", type=float, default=0.6)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--python", action="store_true", help="the Python paths")
    args = ap.parse_args()
    if args.python:
        from rh2_sim.simulation import native_batch

        native_batch.library = lambda: None
    best = profile(args.walks, args.stop_s, args.threads, args.repeats)
    print(f"{args.walks} walks, {args.stop_s} s, {args.threads} thread(s), "
          f"{'Python' if args.python else 'compiled'} paths, fastest of {args.repeats}: "
          "CPU ms per tick")
    for label, ms in best.items():
        print(f"  {ms:8.3f}  {label}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
