"""Instruction counts of the closed loop, independent of the machine's load (callgrind).

    valgrind --tool=callgrind --instr-atstart=no --callgrind-out-file=/tmp/cg.out \\
        python scripts/callgrind_walk_physics.py /tmp/cg.out

Runs the realistic-actuator walk of ``bench.py``'s ``walk_physics`` section, the same walk
with the options off, and bare MuJoCo on the realistic walk's model (``bench._bare``), and
counts only their closed loops: callgrind's instrumentation is switched on around each
(``CALLGRIND_START_INSTRUMENTATION`` / ``CALLGRIND_DUMP_STATS_AT`` through a tiny helper
compiled here with ``cc`` against ``<valgrind/callgrind.h>``), so planning and model
building run uninstrumented. Prints the three counts and their ratios, read from the
dumps ``/tmp/cg.out.1`` … ``.3`` (the argument is valgrind's ``--callgrind-out-file``;
``callgrind_annotate --inclusive=yes`` splits a dump by C function, e.g. ``mj_step``).
Without valgrind the client requests are no-ops and nothing is counted. About 5–8
minutes on the 2-core machine. docs/performance.md §1b.
"""

from __future__ import annotations

import argparse
import contextlib
import ctypes
import re
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "scripts"))

_HELPER = r"""
#include <valgrind/callgrind.h>
void cg_on(void) { CALLGRIND_START_INSTRUMENTATION; CALLGRIND_ZERO_STATS; }
void cg_off(const char* label) { CALLGRIND_DUMP_STATS_AT(label); CALLGRIND_STOP_INSTRUMENTATION; }
"""


def _helper(tmp: Path) -> ctypes.CDLL:
    src, lib = tmp / "cgctl.c", tmp / "cgctl.so"
    src.write_text(_HELPER)
    subprocess.run(["cc", "-O1", "-shared", "-fPIC", "-o", str(lib), str(src)], check=True)
    out = ctypes.CDLL(str(lib))
    out.cg_off.argtypes = [ctypes.c_char_p]
    return out


@contextlib.contextmanager
def _counted_closed_loop(lib: ctypes.CDLL, label: list[str]):
    """Within the block, every ``run_closed_loop`` of :mod:`rh2_sim.walk.run` is counted by
    callgrind and dumped under ``label[0]`` (the caller may change it between walks)."""
    import rh2_sim.walk.run as walk_run

    loop = walk_run.run_closed_loop

    def counted(*args, **kwargs):
        lib.cg_on()
        try:
            return loop(*args, **kwargs)
        finally:
            lib.cg_off(label[0].encode())

    walk_run.run_closed_loop = counted
    try:
        yield
    finally:
        walk_run.run_closed_loop = loop


def _totals(out_file: str) -> dict[str, int]:
    """label -> instruction count, from the dumps ``out_file.N``."""
    found = {}
    for dump in sorted(Path(out_file).parent.glob(Path(out_file).name + ".*")):
        text = dump.read_text(errors="replace")
        label = re.search(r"^desc: Trigger: Client Request: (\S+)", text, re.M)
        total = re.search(r"^summary: (\d+)", text, re.M)
        if label and total:
            found[label.group(1)] = int(total.group(1))
    return found


def _count_bare(lib: ctypes.CDLL, result, plan) -> None:
    """Count ``bench._bare`` (plain ``mj_step`` on ``result``'s model) as the dump "bare"."""
    import bench

    lib.cg_on()
    bench._bare(result, plan)
    lib.cg_off(b"bare")


def _dumps(out_file: str, labels: tuple[str, ...]) -> dict[str, int] | None:
    """The counts of ``labels`` from the dumps of ``out_file`` (:func:`_totals`), or None
    (and a line saying how to run the script) when valgrind wrote none of them."""
    counts = _totals(out_file)
    if not all(name in counts for name in labels):
        print("no callgrind dumps found: run under valgrind --tool=callgrind "
              "--instr-atstart=no --callgrind-out-file=FILE")
        return None
    return counts


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("out", help="valgrind's --callgrind-out-file (the dumps are OUT.1 ...)")
    args = ap.parse_args()
    import bench

    import rh2_sim.walk.run as walk_run
    from rh2_sim.walk import WalkConfig

    with tempfile.TemporaryDirectory() as tmp:
        lib = _helper(Path(tmp))
        scenario, plan = bench._plan()
        label = ["realistic"]
        with _counted_closed_loop(lib, label):
            result = walk_run.run_walk(bench.realistic_config(scenario), plan)
            label[0] = "walk"
            walk_run.run_walk(WalkConfig(scenario=scenario), plan)
        _count_bare(lib, result, plan)
    counts = _dumps(args.out, ("realistic", "walk", "bare"))
    if counts is None:
        return
    r, w, b = counts["realistic"], counts["walk"], counts["bare"]
    print(f"instructions: realistic {r:.4g}, walk {w:.4g}, bare {b:.4g}; "
          f"realistic/walk {r / w:.3f}, realistic/bare {r / b:.3f}, walk/bare {w / b:.3f}")


if __name__ == "__main__":
    main()
