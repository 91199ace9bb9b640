"""Why bare MuJoCo scales as it does on this machine: the same walk models stepped with held
controls on 1 and on 2 threads or processes, several ways (issue 14's
``walk_batch.thread_scaling`` >= 1.7 needs the machine to give bare MuJoCo about that).

    python scripts/thread_scaling.py [--walks 16] [--ticks 150] [--repeats 3]

Every variant does the same work (``walks`` paper-step models from ``bench.py``'s draws,
``ticks`` control ticks of ``mj_step(m, d, 12)`` each, from the same saved state) and
reports the wall time on 1 and on 2 workers; ``scaling`` = wall(1) / wall(2) (2.0: two
independent cores). Runs are interleaved (1, 2, 1, 2, ...), median over ``repeats``:

- ``spin``: a pure-Python integer loop in 1 and 2 processes: how much a second core gives
  to work that touches no memory (2.0 on two real cores; ≈ 1.2–1.3 on two hyperthreads of
  one core, or on a host that does not give the VM two idle cores);
- ``processes``: the walk models split in contiguous halves stepped in 1 and 2 spawned
  processes, all ticks in one go (no GIL, no shared memory, no barrier);
- ``threads_free``: the same in 1 and 2 threads of this process (the GIL released in
  ``mj_step``), all ticks in one go per thread: no per-tick barrier;
- ``threads_per_tick``: as :class:`rh2_sim.simulation.batch_stepper.BatchStepper` and
  ``bench.py walk_batch``'s bare reference: per tick, each thread steps its chunk once,
  then all join (the barrier a closed loop needs, since the controller reads every walk).

``threads_per_tick`` against ``threads_free`` is the cost of the per-tick hand-off;
``threads_free`` against ``processes`` the cost of sharing one process (GIL between calls,
allocator); ``processes`` against ``spin`` what the models' memory traffic costs; ``spin``
what the machine gives at all. ``cpu_us_per_step`` (thread or process CPU time per physics
step, 1 and 2 workers) rises with 2 workers when they slow each other down (shared core,
cache, memory bandwidth) and stays when the second worker only waits. The load average is
recorded: on a machine shared with other jobs the scaling says little.
"""

from __future__ import annotations

import argparse
import json
import multiprocessing
import os
import statistics
import sys
import threading
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import mujoco
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

SPIN_N = 20_000_000
"""Iterations of the ``spin`` loop on 1 worker (≈ 1 s); half each on 2."""
WARMUP_TICKS = 5
"""Untimed ticks a worker process steps first (its fresh MjData's pages touched), then
restores."""
_STATE = mujoco.mjtState.mjSTATE_INTEGRATION


def _models(walks: int) -> tuple[list, list[np.ndarray], int]:
    """(model, data) per walk at its walk's initial state, the saved states, and the
    physics steps per control tick."""
    from bench import _plan, _walk_batch_configs

    from rh2_sim.walk.run import walk_setup

    scenario, plan = _plan()
    pairs, states = [], []
    for c in _walk_batch_configs(scenario, walks):
        s = walk_setup(c, plan)
        p = s.legs.plant
        cols = [plan.joint_names.index(n) for n in s.legs.joint_names]
        p.reset(plan.q_rad[0, cols][None], qpos=s.initial_qpos)
        state = np.empty(mujoco.mj_stateSize(p.model, _STATE))
        mujoco.mj_getState(p.model, p.data, state, _STATE)
        pairs.append((p.model, p.data))
        states.append(state)
    cyc = round(scenario.timing.control_dt_s / pairs[0][0].opt.timestep)
    return pairs, states, cyc


def _restore(pairs, states) -> None:
    for (m, d), s in zip(pairs, states, strict=True):
        mujoco.mj_setState(m, d, s, _STATE)


def _chunks(n: int, parts: int) -> list[range]:
    bounds = [round(j * n / parts) for j in range(parts + 1)]
    return [range(a, b) for a, b in zip(bounds[:-1], bounds[1:], strict=True)]


def _step_all(pairs, members, ticks: int, cyc: int) -> float:
    """Step ``members`` for ``ticks`` ticks; return this thread's CPU time [s]."""
    c0 = time.thread_time()
    for _ in range(ticks):
        for i in members:
            mujoco.mj_step(pairs[i][0], pairs[i][1], cyc)
    return time.thread_time() - c0


def _threads_free(pairs, ticks, cyc, workers) -> tuple[float, float]:
    cpu = [0.0] * workers
    chunks = _chunks(len(pairs), workers)

    def run(j):
        cpu[j] = _step_all(pairs, chunks[j], ticks, cyc)

    threads = [threading.Thread(target=run, args=(j,)) for j in range(1, workers)]
    w0 = time.perf_counter()
    for t in threads:
        t.start()
    run(0)
    for t in threads:
        t.join()
    return time.perf_counter() - w0, sum(cpu)


def _threads_per_tick(pairs, ticks, cyc, workers) -> tuple[float, float]:
    from concurrent.futures import ThreadPoolExecutor

    chunks = _chunks(len(pairs), workers)
    cpu = [0.0] * workers

    def run(j):
        cpu[j] += _step_all(pairs, chunks[j], 1, cyc)

    pool = ThreadPoolExecutor(workers - 1) if workers > 1 else None
    w0 = time.perf_counter()
    for _ in range(ticks):
        futures = [pool.submit(run, j) for j in range(1, workers)] if pool else []
        run(0)
        for f in futures:
            f.result()
    wall = time.perf_counter() - w0
    if pool:
        pool.shutdown()
    return wall, sum(cpu)


def _wait_until(start: float) -> None:
    """Sleep until ``time.perf_counter() == start`` (CLOCK_MONOTONIC: one clock for every
    process of the machine), so that the workers start their timed part together."""
    while (left := start - time.perf_counter()) > 0:
        time.sleep(min(left, 0.01))


def _process_job(args) -> tuple[float, float]:
    """(start, models, states, ticks, cyc) in a worker process: from ``start`` on, step
    them all. Returns (end instant, CPU time [s]) of the stepping alone."""
    start, models, states, ticks, cyc = args
    pairs = [(m, mujoco.MjData(m)) for m in models]
    _restore(pairs, states)
    _step_all(pairs, range(len(pairs)), WARMUP_TICKS, cyc)
    _restore(pairs, states)
    _wait_until(start)
    cpu = _step_all(pairs, range(len(pairs)), ticks, cyc)
    return time.perf_counter(), cpu


def _spin_job(args) -> tuple[float, float]:
    start, n = args
    _wait_until(start)
    c0 = time.thread_time()
    x = 0
    for i in range(n):
        x += i
    return time.perf_counter(), time.thread_time() - c0


START_DELAY_S = 0.5
"""The processes' timed part starts this long after submission (pickling, set-up)."""


def _in_processes(pool, jobs, fn) -> tuple[float, float]:
    """Wall time from the common start to the last end, summed CPU time."""
    start = time.perf_counter() + START_DELAY_S
    got = list(pool.map(fn, [(start, *job) for job in jobs]))
    return max(end for end, _ in got) - start, sum(cpu for _, cpu in got)


def _measure(run, repeats: int, before=None, steps: int | None = None) -> dict:
    """``run(workers) -> (wall_s, cpu_s)`` on 1 and 2 workers, interleaved ``repeats``
    times (``before()`` ahead of each): median walls, ``scaling`` = wall(1) / wall(2), and
    the CPU per physics step [µs] if ``steps`` is given (else the CPU time [s])."""
    walls: dict[int, list[float]] = {1: [], 2: []}
    cpus: dict[int, list[float]] = {1: [], 2: []}
    for _ in range(repeats):
        for w in (1, 2):
            if before is not None:
                before()
            wall, cpu = run(w)
            walls[w].append(wall)
            cpus[w].append(cpu)
    wall = {w: statistics.median(v) for w, v in walls.items()}
    cpu = {w: statistics.median(v) for w, v in cpus.items()}
    row = {"wall_s": {str(w): round(v, 4) for w, v in wall.items()},
           "scaling": round(wall[1] / wall[2], 3),
           "scaling_each_repeat": [round(a / b, 3) for a, b in
                                   zip(walls[1], walls[2], strict=True)]}
    if steps is not None:
        row["cpu_us_per_step"] = {str(w): round(1e6 * v / steps, 2) for w, v in cpu.items()}
    else:
        row["cpu_s"] = {str(w): round(v, 4) for w, v in cpu.items()}
    return row


def spin_scaling(repeats: int = 3) -> dict:
    """The ``spin`` variant alone (no models): what a second core gives to pure-Python
    work in a second process on this machine now (``bench.py walk_batch`` records it)."""
    pool = ProcessPoolExecutor(2, mp_context=multiprocessing.get_context("spawn"))
    try:
        _in_processes(pool, [(1000,), (1000,)], _spin_job)  # both workers up
        return _measure(lambda w: _in_processes(pool, [(SPIN_N * 2 // w,)] * w, _spin_job),
                        repeats)
    finally:
        pool.shutdown()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--walks", type=int, default=16)
    ap.add_argument("--ticks", type=int, default=150)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--json", type=Path, default=None, help="also write the result here")
    args = ap.parse_args()
    for name in ("walks", "ticks", "repeats"):
        if getattr(args, name) < 1:
            ap.error(f"--{name} {getattr(args, name)}: allowed: an integer >= 1")
    load_before = os.getloadavg()
    pairs, states, cyc = _models(args.walks)
    steps = args.walks * args.ticks * cyc
    models = [m for m, _ in pairs]
    ctx = multiprocessing.get_context("spawn")
    pool = ProcessPoolExecutor(2, mp_context=ctx)
    _in_processes(pool, [(1000,), (1000,)], _spin_job)  # both workers up before timing
    variants = {
        "spin": lambda w: _in_processes(pool, [(SPIN_N * 2 // w,)] * w, _spin_job),
        "processes": lambda w: _in_processes(
            pool, [([models[i] for i in c], [states[i] for i in c], args.ticks, cyc)
                   for c in _chunks(len(pairs), w)], _process_job),
        "threads_free": lambda w: _threads_free(pairs, args.ticks, cyc, w),
        "threads_per_tick": lambda w: _threads_per_tick(pairs, args.ticks, cyc, w),
    }
    out = {}
    for name, run in variants.items():
        out[name] = row = _measure(run, args.repeats, lambda: _restore(pairs, states),
                                   None if name == "spin" else steps)
        print(f"{name:17s} scaling {row['scaling']:.2f}  (wall 1: {row['wall_s']['1']:.3f} s, "
              f"2: {row['wall_s']['2']:.3f} s)", flush=True)
    pool.shutdown()
    doc = {"walks": args.walks, "ticks": args.ticks, "steps_per_tick": cyc,
           "repeats": args.repeats, "variants": out, "cores": os.cpu_count(),
           "load_average_before": [round(x, 2) for x in load_before],
           "load_average_after": [round(x, 2) for x in os.getloadavg()],
           "date": time.strftime("%Y-%m-%d %H:%M:%S")}
    text = json.dumps(doc, indent=1)
    if args.json is not None:
        args.json.write_text(text + "\n")
    print(text)


if __name__ == "__main__":
    main()
