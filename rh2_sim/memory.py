"""Refuse, before allocating, a run whose recording would not fit in this machine's memory.

A command estimates the bytes its recording needs (ticks × channels × bytes per sample,
e.g. :meth:`rh2_sim.simulation.recording.Recording.bytes_for`) and calls
:func:`check_fits`, which compares them with the memory available now (``MemAvailable``
of ``/proc/meminfo``, else the physical memory from ``os.sysconf``).

A long-lived worker that builds and frees large native objects batch after batch (a walk
study's MuJoCo data, several MB each) calls :func:`release_freed_memory` after each batch:
the C allocator otherwise keeps the freed pages, fragmented, and the process's resident
memory creeps up with the batches it has run instead of staying at one batch's.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import gc
import math
import os
from pathlib import Path

from rh2_sim.errors import ConfigError

__all__ = ["available_memory_bytes", "format_bytes", "format_seconds", "check_fits",
           "release_freed_memory"]

_MEMINFO = Path("/proc/meminfo")


def available_memory_bytes() -> int:
    """Memory available to a new allocation [bytes]: ``MemAvailable`` where Linux reports
    it, else the physical memory (``SC_PHYS_PAGES × SC_PAGE_SIZE``)."""
    try:
        for line in _MEMINFO.read_text().splitlines():
            if line.startswith("MemAvailable:"):
                return int(line.split()[1]) * 1024  # reported in kB
    except (OSError, ValueError, IndexError):
        pass
    return os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")


def format_bytes(n: float) -> str:
    """``n`` bytes in decimal units with 2 significant digits: ``2.9 TB``, ``23 GB``."""
    if not math.isfinite(n):
        return "unbounded memory"
    for unit, size in (("PB", 1e15), ("TB", 1e12), ("GB", 1e9), ("MB", 1e6), ("kB", 1e3)):
        if n >= size:
            return f"{n / size:.2g} {unit}" if n / size < 100 else f"{n / size:.0f} {unit}"
    return f"{n:.0f} B"


def format_seconds(t_s: float) -> str:
    """A duration as typed: ``1e9``, ``4``, ``0.25`` (no ``e+09``)."""
    return f"{t_s:.6g}".replace("e+0", "e").replace("e+", "e")


def check_fits(what: str, n_bytes: float, *, at_least: bool = False,
               available_bytes: int | None = None) -> None:
    """Raise :class:`ConfigError` if ``n_bytes`` (the recording of ``what``, e.g. ``"joint
    --duration 1e9 s"``; ``at_least``: a lower bound) exceeds the memory available
    (``available_bytes``, default :func:`available_memory_bytes`)."""
    have = available_memory_bytes() if available_bytes is None else available_bytes
    if not n_bytes <= have:  # NaN and inf refused too
        raise ConfigError(f"{what} would record {'at least ' if at_least else ''}"
                          f"{format_bytes(n_bytes)}; this machine has {format_bytes(have)} "
                          f"available")


def _malloc_trim():
    """glibc's ``malloc_trim`` (None where the C library has none: musl, macOS)."""
    try:
        libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6")
        trim = libc.malloc_trim
    except (OSError, AttributeError):
        return None
    trim.argtypes, trim.restype = [ctypes.c_size_t], ctypes.c_int
    return trim


_TRIM = _malloc_trim()


def release_freed_memory() -> bool:
    """Collect Python's garbage, then give the C heap's free pages back to the system
    (glibc ``malloc_trim(0)``: every arena, free pages inside the heap too). Changes no
    live object. Returns whether the allocator could be asked (False: not glibc)."""
    gc.collect()
    if _TRIM is None:
        return False
    _TRIM(0)
    return True
