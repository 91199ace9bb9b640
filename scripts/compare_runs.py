"""Compare two run directories bit for bit: every array of every ``*.npz`` with
``numpy.array_equal`` (NaN equal to NaN) and ``summary.json`` without its timing keys.

    python scripts/compare_runs.py DIR_A DIR_B

Exit status 0 when everything is identical, 1 otherwise (each difference printed).
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Mapping
from pathlib import Path

import numpy as np

TIMING_KEYS = {"wall_time_s", "realtime_factor", "created", "provenance", "timing"}
"""summary.json keys that differ from run to run by design (wall clock, host)."""


def _strip(value):
    if isinstance(value, dict):
        return {k: _strip(v) for k, v in value.items() if k not in TIMING_KEYS}
    if isinstance(value, list):
        return [_strip(v) for v in value]
    return value


def differing_arrays(x: Mapping[str, np.ndarray], y: Mapping[str, np.ndarray]) -> list[str]:
    """The names whose arrays differ between ``x`` and ``y`` bit for bit (NaN equal to NaN)
    or that only one of them has, sorted."""
    return sorted(k for k in set(x) | set(y)
                  if k not in x or k not in y
                  or not np.array_equal(x[k], y[k], equal_nan=np.asarray(x[k]).dtype.kind in "fc"))


def compare(a: Path, b: Path) -> list[str]:
    """The differences between run directories ``a`` and ``b`` (empty: identical)."""
    out = []
    for path in sorted(a.glob("*.npz")):
        other = b / path.name
        if not other.exists():
            out.append(f"{path.name}: missing in {b}")
            continue
        with np.load(path) as x, np.load(other) as y:
            out += [f"{path.name}:{name}: differs or only in one run"
                    for name in differing_arrays(dict(x), dict(y))]
    sa, sb = (json.loads((d / "summary.json").read_text()) for d in (a, b))
    if _strip(sa) != _strip(sb):
        out.append("summary.json: differs (timing keys ignored)")
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("a", type=Path)
    parser.add_argument("b", type=Path)
    args = parser.parse_args()
    diffs = compare(args.a, args.b)
    for d in diffs:
        print(d)
    print("identical" if not diffs else f"{len(diffs)} difference(s)")
    sys.exit(1 if diffs else 0)


if __name__ == "__main__":
    main()
