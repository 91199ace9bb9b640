"""Exclusive claims of output paths: at most one run writes a given ``--out`` at a time.

A run claims ``<out>`` by holding an exclusive ``flock`` on the sibling lock file
``.<name>.lock``, which holds the claimant's pid. The kernel drops the lock when the process
ends, however it ends (even ``kill -9``), so a killed run never leaves a stale claim; the
lock file itself is removed when the claim is released. A second run that finds the lock
held stops at once with one line naming the holder's pid.

Claims are kept per process: claiming a path this process already holds returns the same
claim, so a command can claim its ``--out`` before its long work
(:func:`rh2_sim.run_directory.check_destination`) and write it later
(:func:`rh2_sim.run_directory.atomic_run_dir`). The CLI releases every claim still held when a
command ends (:func:`release_all`). Directories created to hold the lock file (a new
``runs/``) are removed again on release if they are still empty.
"""

from __future__ import annotations

import fcntl
import os
from dataclasses import dataclass, field
from pathlib import Path

from rh2_sim.errors import ConfigError

__all__ = ["Claim", "claim", "is_held", "release", "release_all", "lock_path"]


@dataclass(frozen=True)
class Claim:
    """The lock on ``out`` held by this process (``fd`` is the locked lock file)."""

    out: Path
    lock: Path
    fd: int
    made_dirs: list[Path] = field(default_factory=list)


_HELD: dict[Path, Claim] = {}


def _key(out: str | Path) -> Path:
    return Path(os.path.abspath(out))


def lock_path(out: str | Path) -> Path:
    """The lock file that claims ``out``: ``.<name>.lock`` beside it."""
    out = _key(out)
    return out.with_name(f".{out.name}.lock")


def _make_parents(path: Path) -> list[Path]:
    """Create ``path`` and its missing ancestors; return the ones created, deepest first."""
    missing = []
    while not os.path.lexists(path):
        missing.append(path)
        path = path.parent
    made = []
    for p in reversed(missing):
        try:
            p.mkdir()
        except FileExistsError:  # created meanwhile by someone else: not ours
            continue
        made.append(p)
    return made[::-1]


def _remove_dirs(dirs: list[Path]) -> None:
    for d in dirs:  # deepest first; only those this process created, only if empty
        try:
            d.rmdir()
        except OSError:
            break


def _holder(fd: int) -> str:
    try:
        text = os.pread(fd, 32, 0).decode("ascii", "replace").strip()
    except OSError:
        text = ""
    return f"pid {text}" if text.isdigit() else "pid unknown"


def _lock(lock: Path, shown: str) -> int:
    while True:
        fd = os.open(lock, os.O_RDWR | os.O_CREAT | os.O_CLOEXEC, 0o666)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            who = _holder(fd)
            os.close(fd)
            raise ConfigError(f"output directory {shown!r} is being written by another run "
                              f"({who}); wait for it to finish or choose another --out"
                              ) from None
        except BaseException:
            os.close(fd)
            raise
        try:  # the file may have been released and removed between open and flock
            if os.stat(lock).st_ino == os.fstat(fd).st_ino:
                return fd
        except FileNotFoundError:
            pass
        os.close(fd)


def is_held(out: str | Path) -> bool:
    """Whether this process holds the claim of ``out``."""
    return _key(out) in _HELD


def claim(out: str | Path) -> Claim:
    """Claim ``out`` for this process (see module docstring); raise
    :class:`~rh2_sim.errors.ConfigError` on one line if another process holds it."""
    key = _key(out)
    if key in _HELD:
        return _HELD[key]
    made = _make_parents(key.parent)
    try:
        fd = _lock(lock_path(key), str(out))
        os.ftruncate(fd, 0)
        os.pwrite(fd, f"{os.getpid()}\n".encode("ascii"), 0)
    except BaseException:
        _remove_dirs(made)
        raise
    _HELD[key] = c = Claim(out=key, lock=lock_path(key), fd=fd, made_dirs=made)
    return c


def release(out: str | Path) -> None:
    """Release this process's claim of ``out`` (if any) and remove its lock file."""
    c = _HELD.pop(_key(out), None)
    if c is None:
        return
    try:
        os.unlink(c.lock)  # while still locked: a waiting run retries on a new file
    except FileNotFoundError:
        pass
    finally:
        os.close(c.fd)
        _remove_dirs(c.made_dirs)


def release_all() -> None:
    """Release every claim this process holds."""
    for key in list(_HELD):
        release(key)
