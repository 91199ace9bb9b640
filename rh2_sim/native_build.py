"""Compiled fast paths: C sources compiled once with the machine's C compiler and loaded
with :mod:`ctypes` (the plant's per-step loop, :mod:`rh2_sim.plant.native`, and any later
kernel).

Every kernel is compiled with :data:`FLAGS` (``-ffp-contract=off``, no fast-math: no fused
multiply-add, no reassociation), so C expressions written in the Python code's order give
its IEEE double results bit for bit. The shared library is cached per user
(``$RH2_SIM_CACHE_DIR``, else ``$XDG_CACHE_HOME/rh2-sim``, else ``~/.cache/rh2-sim``), keyed
by a hash of the source, the flags, the compiler and the platform. Where no compiler is
found, or ``RH2_SIM_NATIVE=0`` is set, :func:`compiled` returns ``None`` and the caller keeps
its Python path (same numbers, slower).
"""

from __future__ import annotations

import ctypes
import functools
import glob
import hashlib
import os
import platform
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import mujoco

__all__ = ["FLAGS", "cache_dir", "compiled", "mujoco_function", "native_enabled"]

FLAGS = ("-O2", "-std=c99", "-fPIC", "-shared", "-ffp-contract=off", "-fno-fast-math")
"""No fused multiply-add, no reassociation: the numpy expressions' roundings exactly."""


def native_enabled() -> bool:
    """False when ``RH2_SIM_NATIVE=0`` asks for the Python paths everywhere."""
    return os.environ.get("RH2_SIM_NATIVE", "1") != "0"


def cache_dir() -> Path:
    """Where compiled kernels are kept."""
    if os.environ.get("RH2_SIM_CACHE_DIR"):
        return Path(os.environ["RH2_SIM_CACHE_DIR"])
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "rh2-sim"


@functools.cache
def libmujoco() -> ctypes.CDLL | None:
    """The ``libmujoco`` of the ``mujoco`` package (already loaded by its bindings)."""
    here = os.path.dirname(mujoco.__file__)
    names = sorted(glob.glob(os.path.join(here, "libmujoco.so*"))
                   + glob.glob(os.path.join(here, "libmujoco*.dylib")))
    for name in names:
        try:
            return ctypes.CDLL(name)
        except OSError:
            continue
    return None


def mujoco_function(name: str) -> int | None:
    """The address of MuJoCo's C function ``name`` (e.g. ``"mj_step"``), or ``None``."""
    lib = libmujoco()
    if lib is None or not hasattr(lib, name):
        return None
    return ctypes.cast(getattr(lib, name), ctypes.c_void_p).value


def _compile(name: str, source: str, cache: Path) -> Path | None:
    """The shared library of ``source``, compiled once into ``cache``."""
    compiler = shutil.which(os.environ.get("CC", "cc")) or shutil.which("gcc")
    if compiler is None:
        return None
    key = hashlib.sha256("\0".join((source, *FLAGS, compiler, platform.machine(),
                                    sys.platform)).encode()).hexdigest()[:16]
    target = cache / f"{name}_{key}.so"
    if target.is_file():
        return target
    cache.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(dir=cache) as tmp:
        src, out = Path(tmp) / f"{name}.c", Path(tmp) / f"{name}.so"
        src.write_text(source)
        done = subprocess.run([compiler, *FLAGS, "-o", str(out), str(src), "-lm"],
                              capture_output=True, timeout=120, check=False)
        if done.returncode != 0 or not out.is_file():
            return None
        os.replace(out, target)  # atomic: concurrent processes see a whole file or none
    return target


def compiled(name: str, source: str) -> ctypes.CDLL | None:
    """``source`` compiled (once per user and source) and loaded, or ``None`` where
    unavailable (no C compiler, a failed build, ``RH2_SIM_NATIVE=0``). ``name`` names the
    cached file."""
    if not native_enabled():
        return None
    try:
        path = _compile(name, source, cache_dir())
        return None if path is None else ctypes.CDLL(str(path))
    except (OSError, subprocess.SubprocessError):
        return None
