"""Where a result came from: the ``provenance`` block of every ``summary.json`` and ``run.json``.

The rule for what a run directory's JSON depends on (docs/outputs.md): every key is a
function of the command's inputs and seed, except the two *run blocks* named in
:data:`RUN_BLOCKS`:

- ``provenance`` (:func:`provenance`): package and library versions, the git commit, the
  command line and the UTC time the command started;
- ``timing``: the wall-clock durations of this invocation [s] (and, for a resumed Monte
  Carlo study, how many batches it ran).

Two runs with the same inputs and seed give the same JSON once these two blocks are
dropped (:func:`without_run_blocks`; tests/reliability/test_determinism.py).
"""

from __future__ import annotations

import platform
import subprocess
import sys
from collections.abc import Mapping, Sequence
from datetime import UTC, datetime
from importlib import metadata
from pathlib import Path

import rh2_sim

__all__ = ["RUN_BLOCKS", "PACKAGE_DIR", "LIBRARIES", "GIT_TIMEOUT_S", "git_commit",
           "library_version", "provenance", "without_run_blocks"]

RUN_BLOCKS = ("provenance", "timing")
"""The only top-level blocks of a ``summary.json`` that are not a function of the inputs and
the seed."""

PACKAGE_DIR = Path(rh2_sim.__file__).resolve().parent
"""The directory in which ``git`` is asked for the commit (the imported ``rh2_sim``)."""

LIBRARIES = {"mujoco": ("mujoco",), "placo": ("placo",), "pinocchio": ("pin", "pinocchio"),
             "numpy": ("numpy",)}
"""Provenance key -> distribution names to ask :mod:`importlib.metadata`, first found wins."""

GIT_TIMEOUT_S = 2.0
"""Longest wait for one ``git`` call [s]; past it the commit is recorded as unknown (null)."""


def _git(directory: Path, *args: str) -> str | None:
    try:
        done = subprocess.run(["git", "-C", str(directory), *args], capture_output=True,
                              text=True, timeout=GIT_TIMEOUT_S, check=False)
    except (OSError, subprocess.SubprocessError):  # no git, no directory, timeout
        return None
    return done.stdout.strip() if done.returncode == 0 else None


def git_commit(directory: str | Path | None = None) -> str | None:
    """``git rev-parse HEAD`` of the checkout holding ``directory`` (default:
    :data:`PACKAGE_DIR`), or ``None`` if it is not inside a git checkout, git is missing or
    slow, or the package's files are not tracked there (an install inside someone else's
    repository is not a checkout of rh2-sim)."""
    directory = Path(PACKAGE_DIR if directory is None else directory)
    if _git(directory, "ls-files", "--error-unmatch", "--", "__init__.py") is None:
        return None
    return _git(directory, "rev-parse", "HEAD") or None


def library_version(key: str) -> str | None:
    """Installed version of the library :data:`LIBRARIES` ``[key]``, or ``None``."""
    for dist in LIBRARIES[key]:
        try:
            return metadata.version(dist)
        except metadata.PackageNotFoundError:
            continue
    return None


def provenance(argv: Sequence[str] | None = None) -> dict:
    """The ``provenance`` block (JSON-ready), taken now.

    Keys: ``rh2_sim_version`` (``rh2_sim.__version__`` of the imported package),
    ``git_commit`` (:func:`git_commit`, null outside a checkout), ``argv`` (the command
    line, default ``sys.argv``), ``python``, ``mujoco``, ``placo``, ``pinocchio``,
    ``numpy`` (versions; null if not installed), ``time_utc`` (ISO 8601, UTC, seconds).
    """
    block = {"rh2_sim_version": rh2_sim.__version__, "git_commit": git_commit(),
             "argv": [str(a) for a in (sys.argv if argv is None else argv)],
             "python": platform.python_version()}
    block.update({key: library_version(key) for key in LIBRARIES})
    block["time_utc"] = datetime.now(UTC).isoformat(timespec="seconds")
    return block


def without_run_blocks(summary: Mapping) -> dict:
    """``summary`` without :data:`RUN_BLOCKS`: what two runs with the same inputs share."""
    return {k: v for k, v in summary.items() if k not in RUN_BLOCKS}
