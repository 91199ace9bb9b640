"""Memory and time of ``rh2-sim walk-study`` against its number of walks (issue 14: "1000
paper steps x 1 controller: memory <= 2 GB, linear scaling from 100 to 1000 walks").

For each ``--samples`` N, runs the study as a user does (a child process
``python -m rh2_sim walk-study --samples N --workers W --batch-size B ...`` into a fresh
temporary ``--out``, deleted afterwards) and, every ``--interval`` seconds, sums the memory
of that process and all its descendants (the workers, the resource tracker;
``process_tree.tree_memory``: the sum of RSS, which counts shared library pages once per
process, and the sum of PSS, which shares them out). Reports per N: the wall time, the CPU
time of the whole tree (``RUSAGE_CHILDREN``: the study's process and the workers it waited
for), both per walk, the peak summed RSS and PSS, the largest single process's peak RSS,
and the summed RSS over time (to see whether it grows with the walks done). Then the
scaling from the smallest N to each larger one: per-walk wall and CPU ratios (1.0 =
linear) and the peak memory ratio (1.0 = flat).

    python scripts/walk_study_memory.py [--samples 100,1000] [--workers 2] [--batch-size 25]
        [--controllers ipid] [--seed 0] [--interval 0.25] [--json walk_study_memory.json]

The machine's load average is recorded before and after each run: the per-walk times are
only comparable between runs on an equally loaded machine; the memory is not affected.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from process_tree import tree_memory  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
MEMORY_TARGET_GB = 2.0
"""Issue 14: a 1000-walk study (one controller) within 2 GB."""


class _Sampler(threading.Thread):
    """Samples :func:`tree_memory` of ``pid`` every ``interval_s`` until stopped."""

    def __init__(self, pid: int, interval_s: float):
        super().__init__(daemon=True)
        self.pid, self.interval_s = pid, interval_s
        self.samples: list[tuple[float, dict]] = []
        self.stop = threading.Event()

    def run(self) -> None:
        t0 = time.perf_counter()
        while not self.stop.is_set():
            self.samples.append((time.perf_counter() - t0, tree_memory(self.pid)))
            self.stop.wait(self.interval_s)


def _timeline(samples: list[tuple[float, dict]], points: int = 40) -> list[list[float]]:
    """[t_s, summed RSS GB, summed PSS GB, processes]: the maximum over each of ``points``
    equal slices of the run."""
    if not samples:
        return []
    end = samples[-1][0] or 1.0
    slices: dict[int, list[float]] = {}
    for t, m in samples:
        j = min(points - 1, int(points * t / end))
        row = slices.setdefault(j, [t, 0.0, 0.0, 0])
        row[0] = t
        row[1] = max(row[1], m["rss_bytes"] / 1e9)
        row[2] = max(row[2], m["pss_bytes"] / 1e9)
        row[3] = max(row[3], m["processes"])
    return [[round(r[0], 1), round(r[1], 3), round(r[2], 3), r[3]]
            for _, r in sorted(slices.items())]


def run_study(samples: int, args: argparse.Namespace) -> dict:
    """One ``rh2-sim walk-study`` of ``samples`` walks, measured (see module docstring)."""
    tmp = Path(tempfile.mkdtemp(prefix="walk-study-memory-"))
    out = tmp / "study"
    cmd = [sys.executable, "-m", "rh2_sim", "walk-study", "--samples", str(samples),
           "--workers", str(args.workers), "--batch-size", str(args.batch_size),
           "--controllers", args.controllers, "--seed", str(args.seed),
           "--out", str(out), "--no-progress"]
    load_before = os.getloadavg()
    ru0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    try:
        proc = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                text=True)
        sampler = _Sampler(proc.pid, args.interval)
        sampler.start()
        stdout, stderr = proc.communicate()
        wall = time.perf_counter() - t0
        sampler.stop.set()
        sampler.join()
        ru1 = resource.getrusage(resource.RUSAGE_CHILDREN)
        if proc.returncode != 0:
            raise SystemExit(f"walk-study --samples {samples} exited {proc.returncode}:\n"
                             f"{stderr[-2000:]}")
        import pyarrow.parquet as pq

        rows = pq.read_metadata(out / "results.parquet").num_rows
        expected = samples * len(args.controllers.split(","))
        if rows != expected:
            raise SystemExit(f"results.parquet has {rows} rows, expected {expected}")
        summary = json.loads((out / "summary.json").read_text())
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    cpu = (ru1.ru_utime - ru0.ru_utime) + (ru1.ru_stime - ru0.ru_stime)
    mem = [m for _, m in sampler.samples]
    peak = {k: max((m[k] for m in mem), default=0) for k in
            ("rss_bytes", "pss_bytes", "largest_rss_bytes", "processes")}
    return {
        "samples": samples, "command": " ".join(["rh2-sim", *cmd[3:-3], "--no-progress"]),
        "wall_s": round(wall, 2), "cpu_s": round(cpu, 2),
        "wall_s_per_walk": wall / samples, "cpu_s_per_walk": cpu / samples,
        "cpu_percent": round(100 * cpu / wall, 1),
        "peak_summed_rss_gb": round(peak["rss_bytes"] / 1e9, 3),
        "peak_summed_pss_gb": round(peak["pss_bytes"] / 1e9, 3),
        "peak_largest_process_rss_gb": round(peak["largest_rss_bytes"] / 1e9, 3),
        "largest_process_maxrss_gb": round(ru1.ru_maxrss / 1e6, 3),  # any child so far, kB
        "processes_max": peak["processes"], "memory_samples": len(mem),
        "fell_fraction": {c: s["fell_fraction"] for c, s in summary["controllers"].items()},
        "load_average_before": [round(x, 2) for x in load_before],
        "load_average_after": [round(x, 2) for x in os.getloadavg()],
        "summed_memory_over_time": _timeline(sampler.samples),
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--samples", default="100,1000", help="walk counts, comma-separated")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--batch-size", type=int, default=25)
    ap.add_argument("--controllers", default="ipid")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--interval", type=float, default=0.25, metavar="S",
                    help="memory sampling period [s] (default: 0.25)")
    ap.add_argument("--json", type=Path, default=None, help="also write the result here")
    args = ap.parse_args()
    counts = sorted({int(x) for x in args.samples.split(",")})
    if not counts or counts[0] < 1:
        ap.error(f"--samples {args.samples!r}: allowed: walk counts >= 1, comma-separated")
    if not args.interval > 0:
        ap.error(f"--interval {args.interval!r}: allowed: a number > 0 (s)")
    runs = []
    for n in counts:
        print(f"walk-study --samples {n} ...", flush=True)
        runs.append(run_study(n, args))
        r = runs[-1]
        print(f"  {r['wall_s']:.1f} s wall, {r['cpu_s']:.1f} s CPU, peak summed RSS "
              f"{r['peak_summed_rss_gb']:.2f} GB (PSS {r['peak_summed_pss_gb']:.2f} GB), "
              f"largest process {r['peak_largest_process_rss_gb']:.2f} GB", flush=True)
        if args.json is not None:  # what is measured so far survives an interrupt
            args.json.write_text(json.dumps(_document(runs), indent=1) + "\n")
    doc = _document(runs)
    text = json.dumps(doc, indent=1)
    if args.json is not None:
        args.json.write_text(text + "\n")
    print(text)


def _document(runs: list[dict]) -> dict:
    """The runs and their scaling against the first (smallest)."""
    base = runs[0]
    scaling = {str(r["samples"]): {
        "wall_per_walk_ratio": round(r["wall_s_per_walk"] / base["wall_s_per_walk"], 3),
        "cpu_per_walk_ratio": round(r["cpu_s_per_walk"] / base["cpu_s_per_walk"], 3),
        "peak_summed_rss_ratio": round(r["peak_summed_rss_gb"] / base["peak_summed_rss_gb"], 3),
        "peak_summed_pss_ratio": round(r["peak_summed_pss_gb"] / base["peak_summed_pss_gb"], 3),
    } for r in runs[1:]}
    return {"runs": runs, "scaling_vs": base["samples"], "scaling": scaling,
            "memory_target_gb": MEMORY_TARGET_GB, "cores": os.cpu_count(),
            "date": time.strftime("%Y-%m-%d %H:%M:%S")}


if __name__ == "__main__":
    main()
