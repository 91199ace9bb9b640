"""Memory of a process and all its descendants, read from ``/proc`` (Linux), for the
benchmark scripts (``bench_montecarlo.py``, ``walk_study_memory.py``).

:func:`tree_memory` sums over the tree, at one instant: ``rss_bytes`` (``VmRSS``, which
counts a page shared by two processes twice, e.g. the libraries every worker maps) and
``pss_bytes`` (``Pss`` of ``smaps_rollup``: each shared page divided among its sharers, so
the sum is what the tree occupies), and gives the largest single process's RSS.
"""

from __future__ import annotations

import os

__all__ = ["tree_pids", "tree_memory"]


def tree_pids(pid: int) -> list[int]:
    """``pid`` and every live descendant (through each thread's ``children``)."""
    out, stack = [], [pid]
    while stack:
        p = stack.pop()
        try:
            kids = []
            for tid in os.listdir(f"/proc/{p}/task"):
                with open(f"/proc/{p}/task/{tid}/children") as f:
                    kids += [int(c) for c in f.read().split()]
        except OSError:  # gone meanwhile
            continue
        out.append(p)
        stack += kids
    return out


def _field_kb(path: str, name: str) -> int | None:
    try:
        with open(path) as f:
            for line in f:
                if line.startswith(name):
                    return int(line.split()[1])
    except (OSError, ValueError, IndexError):
        pass
    return None


def tree_memory(pid: int) -> dict:
    """At this instant, over ``pid`` and its descendants: ``rss_bytes`` (sum of VmRSS),
    ``pss_bytes`` (sum of Pss; 0 where unreadable), ``largest_rss_bytes`` and
    ``processes``."""
    rss = pss = largest = n = 0
    for p in tree_pids(pid):
        r = _field_kb(f"/proc/{p}/status", "VmRSS:")
        if r is None:  # exited, or a zombie (no memory left)
            continue
        s = _field_kb(f"/proc/{p}/smaps_rollup", "Pss:") or 0
        rss, pss, largest, n = rss + r * 1024, pss + s * 1024, max(largest, r * 1024), n + 1
    return {"rss_bytes": rss, "pss_bytes": pss, "largest_rss_bytes": largest, "processes": n}
