"""Instruction counts of the default walk's closed loop and of bare MuJoCo on its model
(callgrind), independent of the machine's load.

    valgrind --tool=callgrind --instr-atstart=no --callgrind-out-file=/tmp/cg.out \\
        python scripts/callgrind_walk.py /tmp/cg.out [--controller ipid]

As ``scripts/callgrind_walk_physics.py`` (its helper and dump reader), for the walk of
``bench.py``'s ``walk`` section (``rh2-sim walk``) and ``bench._bare`` on the same model:
prints both counts and walk/bare, the instruction-count analogue of
``walk.overhead_vs_bare_cpu`` (it does not see cache misses, which make the Python dearer
inside the loop than alone). With ``PYTHONPATH`` at another checkout it counts that
checkout's code (the before/after of docs/performance.md §1). About 3–5 minutes.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "scripts"))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("out", help="valgrind's --callgrind-out-file (the dumps are OUT.1 ...)")
    ap.add_argument("--controller", default="ipid")
    args = ap.parse_args()
    import bench
    from callgrind_walk_physics import _count_bare, _counted_closed_loop, _dumps, _helper

    import rh2_sim.walk.run as walk_run
    from rh2_sim.walk import WalkConfig

    with tempfile.TemporaryDirectory() as tmp:
        lib = _helper(Path(tmp))
        scenario, plan = bench._plan()
        with _counted_closed_loop(lib, ["walk"]):
            result = walk_run.run_walk(WalkConfig(scenario=scenario,
                                                  controller=args.controller), plan)
        _count_bare(lib, result, plan)
    counts = _dumps(args.out, ("walk", "bare"))
    if counts is None:
        return
    w, b = counts["walk"], counts["bare"]
    ticks = result.time_s.size
    print(f"{args.controller}: instructions walk {w:.4g}, bare {b:.4g}, walk/bare {w / b:.3f}, "
          f"beyond bare {(w - b) / ticks / 1e3:.0f} k per tick ({ticks} ticks)")


if __name__ == "__main__":
    main()
