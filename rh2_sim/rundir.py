"""Atomic run directories: a run directory either does not exist or is complete.

Every command writes its outputs into a temporary sibling ``<out>.partial``, flushes every
file to disk (``fsync``), then renames it to ``<out>`` in one step, so an interrupted or
killed run never leaves ``<out>`` looking complete. An existing ``<out>`` is a finished run
and is never overwritten unless asked (``overwrite=True``). Problems with the destination
(an unwritable parent, a path that is a file) are reported before any work is done by
:func:`check_destination`, as :class:`~rh2_sim.errors.ConfigError` on one line.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from rh2_sim.errors import ConfigError

__all__ = [
    "partial_path",
    "check_destination",
    "check_parent_writable",
    "write_atomic",
    "fsync_tree",
    "commit",
    "atomic_run_dir",
]


def partial_path(out: str | Path) -> Path:
    """The temporary sibling in which ``out`` is written: ``<out>.partial``."""
    out = Path(out)
    return out.with_name(out.name + ".partial")


def _first_existing(path: Path) -> Path:
    path = path.absolute()
    while not path.exists():
        path = path.parent
    return path


def check_destination(out: str | Path, *, overwrite: bool = False) -> Path:
    """Check, before any work, that ``out`` can be created; return it as a :class:`Path`.

    Raises :class:`ConfigError` if ``out`` already holds a run (unless ``overwrite``), is a
    file, or if its nearest existing ancestor is not a writable directory.
    """
    out = Path(out)
    if out.is_file():
        raise ConfigError(f"output directory {str(out)!r} is a file; choose another --out")
    if out.exists() and not overwrite:
        raise ConfigError(f"output directory {str(out)!r} already holds a finished run; "
                          f"choose another --out or delete it")
    check_parent_writable(out, "output directory")
    return out


def check_parent_writable(path: str | Path, what: str = "file") -> None:
    """Raise :class:`ConfigError` unless ``path`` (a ``what``) could be created: its nearest
    existing ancestor must be a writable directory."""
    path = Path(path)
    base = _first_existing(path.parent)
    if not base.is_dir():
        raise ConfigError(f"cannot create {what} {str(path)!r}: {str(base)!r} is not a "
                          f"directory")
    try:  # a real probe: permission bits do not tell for root, read-only mounts, /proc
        Path(tempfile.mkdtemp(prefix=".rh2-sim-probe-", dir=base)).rmdir()
    except OSError as exc:
        raise ConfigError(f"cannot create {what} {str(path)!r}: {str(base)!r} is not "
                          f"writable ({exc.strerror})") from exc


def _fsync(path: Path, directory: bool = False) -> None:
    fd = os.open(path, os.O_RDONLY | (os.O_DIRECTORY if directory else 0))
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def _file_mode(path: Path) -> int:
    """Permission bits for ``path``: an existing file's, else the umask's default."""
    try:
        return path.stat().st_mode & 0o7777
    except OSError:
        return 0o666 & ~_umask()


def _umask() -> int:
    """The process's umask, read without changing it (``os.umask`` would, for every
    thread); 0o022 where ``/proc`` does not say."""
    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith("Umask:"):
                return int(line.split()[1], 8)
    except (OSError, ValueError, IndexError):
        pass
    return 0o022


def write_atomic(path: str | Path, data: str | bytes) -> Path:
    """Write ``data`` (text as UTF-8) to ``path`` through a temporary file, ``fsync`` and
    rename: a reader sees the old content or the new one, never a part. The file keeps its
    permission bits (a new one gets the umask's, as ``open`` would give it)."""
    path = Path(path)
    blob = data.encode("utf-8") if isinstance(data, str) else data
    mode = _file_mode(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        os.fchmod(fd, mode)
        with os.fdopen(fd, "wb") as f:
            f.write(blob)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def fsync_tree(root: str | Path) -> None:
    """``fsync`` every file and directory under ``root`` (and ``root`` itself)."""
    root = Path(root)
    for dirpath, _, files in os.walk(root):
        for name in files:
            _fsync(Path(dirpath) / name)
        _fsync(Path(dirpath), directory=True)


def commit(partial: str | Path, out: str | Path, *, overwrite: bool = False) -> Path:
    """Flush ``partial`` to disk and rename it to ``out`` (replacing a finished ``out``
    only with ``overwrite``)."""
    partial, out = Path(partial), Path(out)
    fsync_tree(partial)
    if out.exists():
        if not overwrite:
            raise ConfigError(f"output directory {str(out)!r} already holds a finished run; "
                              f"choose another --out or delete it")
        old = out.with_name(f".{out.name}.old-{os.getpid()}")
        os.replace(out, old)
        os.replace(partial, out)
        shutil.rmtree(old)
    else:
        os.replace(partial, out)
    _fsync(_first_existing(out.parent), directory=True)
    return out


@contextmanager
def atomic_run_dir(out: str | Path, *, overwrite: bool = False) -> Iterator[Path]:
    """Yield an empty temporary directory to fill; on success rename it to ``out``.

    If the body raises (or is interrupted), the temporary directory is removed and ``out``
    is left as it was. Example::

        with atomic_run_dir(out) as tmp:
            (tmp / "summary.json").write_text(text)
    """
    out = check_destination(out, overwrite=overwrite)
    tmp = partial_path(out)
    shutil.rmtree(tmp, ignore_errors=True)
    try:
        tmp.mkdir(parents=True)
    except OSError as exc:
        raise ConfigError(f"cannot create output directory {str(out)!r}: "
                          f"{exc.strerror}") from exc
    try:
        yield tmp
        commit(tmp, out, overwrite=overwrite)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
