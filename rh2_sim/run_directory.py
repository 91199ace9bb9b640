"""Atomic run directories: a run directory either does not exist or is complete.

Rules (docs/reliability.md, "Run directories"):

- A run first *claims* ``<out>`` (:mod:`rh2_sim.claims`): a second run with the same
  ``--out`` stops at once with one line, so two runs never mix their files.
- A one-shot run (walk, plan, joint, domain) writes into a temporary sibling of its own,
  ``.<name>.partial-<pid>-<random>``, flushes every file to disk (``fsync``), then renames
  it to ``<out>`` in one step, so an interrupted or killed run never leaves ``<out>``
  looking complete. The temporary name is unique per run: a ``<out>.partial`` or anything
  else already there is never touched, let alone deleted.
- An existing ``<out>`` is a finished run and is never overwritten unless asked
  (``overwrite=True``); the final rename refuses to replace anything that appeared meanwhile.
- Files and directories get the mode the umask gives (as every other file), not the
  private ``0600``/``0700`` of :func:`tempfile.mkstemp`/:func:`tempfile.mkdtemp`.

Problems with the destination (an unwritable parent, a path that is a file or a dangling
symbolic link, a run already writing it) are reported before any work is done by
:func:`check_destination`, as :class:`~rh2_sim.errors.ConfigError` on one line.
"""

from __future__ import annotations

import ctypes
import errno
import glob
import os
import shutil
import sys
import tempfile
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from rh2_sim.claims import claim, is_held, release
from rh2_sim.errors import ConfigError

__all__ = [
    "partial_path",
    "temp_sibling",
    "check_destination",
    "check_parent_writable",
    "umask_mode",
    "write_atomic",
    "fsync_tree",
    "rename_no_replace",
    "commit",
    "atomic_run_dir",
    "default_run_dir",
]


def partial_path(out: str | Path) -> Path:
    """The stable partial directory of a resumable study of ``out``: ``<out>.partial``
    (:mod:`rh2_sim.studies.batch_store`; ``--resume`` finds it there)."""
    out = Path(out)
    return out.with_name(out.name + ".partial")


def umask_mode(mode: int = 0o666) -> int:
    """``mode`` with the process's umask applied (what ``open``/``mkdir`` would give)."""
    try:  # Linux >= 4.7 shows it without changing it
        with open("/proc/self/status", encoding="ascii") as f:
            for line in f:
                if line.startswith("Umask:"):
                    return mode & ~int(line.split()[1], 8)
    except (OSError, ValueError, IndexError):
        pass
    mask = os.umask(0o022)
    os.umask(mask)
    return mode & ~mask


def temp_sibling(out: str | Path) -> Path:
    """Create and return a new empty directory ``.<name>.partial-<pid>-<random>`` beside
    ``out`` (its parent must exist), with the umask's mode."""
    out = Path(out)
    tmp = Path(tempfile.mkdtemp(prefix=f".{out.name}.partial-{os.getpid()}-",
                                dir=out.parent))
    os.chmod(tmp, umask_mode(0o777))
    return tmp


def _first_existing(path: Path) -> Path:
    path = path.absolute()
    while not os.path.lexists(path):
        path = path.parent
    return path


def check_destination(out: str | Path, *, overwrite: bool = False) -> Path:
    """Check, before any work, that ``out`` can be created, claim it for this run
    (:func:`rh2_sim.claims.claim`) and return it as a :class:`Path`.

    Raises :class:`ConfigError` if ``out`` already holds a run (unless ``overwrite``), is a
    file or a dangling symbolic link, if its nearest existing ancestor is not a writable
    directory, or if another run is writing it.
    """
    out = Path(out)
    if out.is_symlink() and not out.exists():
        raise ConfigError(f"output directory {str(out)!r} is a dangling symbolic link (to "
                          f"{os.readlink(out)!r}); remove the link or choose another --out")
    if out.is_file():
        raise ConfigError(f"output directory {str(out)!r} is a file; choose another --out")
    if out.exists() and not overwrite:
        raise ConfigError(f"output directory {str(out)!r} already holds a finished run; "
                          f"choose another --out or delete it")
    check_parent_writable(out, "output directory")
    if not is_held(out):
        claim(out)
        _note_leftovers(out)
    return out


def _note_leftovers(out: Path) -> None:
    """Name (on stderr) the temporary directories of earlier, killed runs of ``out``: they
    are not this run's, so they are left for the user to delete."""
    if not out.parent.is_dir():
        return
    for p in sorted(out.parent.glob(f".{glob.escape(out.name)}.partial-*")):
        if p.is_dir() and not p.is_symlink():
            print(f"rh2-sim: note: {str(p)!r} is left over from an interrupted run of "
                  f"{str(out)!r}; delete it", file=sys.stderr)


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
        return umask_mode(0o666)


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


_RENAME_NOREPLACE = 1
_AT_FDCWD = -100


def _renameat2():
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        return libc.renameat2
    except (OSError, AttributeError):
        return None


def rename_no_replace(src: str | Path, dst: str | Path) -> None:
    """Rename ``src`` to ``dst``; raise :class:`FileExistsError` if ``dst`` exists (even an
    empty directory, which a plain rename would silently replace). Linux ``renameat2``
    with ``RENAME_NOREPLACE``; elsewhere a check then a rename."""
    fn = _renameat2()
    if fn is not None:
        if fn(_AT_FDCWD, os.fsencode(src), _AT_FDCWD, os.fsencode(dst),
              _RENAME_NOREPLACE) == 0:
            return
        err = ctypes.get_errno()
        if err not in (errno.ENOSYS, errno.EINVAL):  # not supported here: fall back
            raise OSError(err, os.strerror(err), str(dst))
    if os.path.lexists(dst):
        raise FileExistsError(errno.EEXIST, os.strerror(errno.EEXIST), str(dst))
    os.rename(src, dst)


def commit(partial: str | Path, out: str | Path, *, overwrite: bool = False) -> Path:
    """Flush ``partial`` to disk and rename it to ``out`` (replacing a finished ``out``
    only with ``overwrite``)."""
    partial, out = Path(partial), Path(out)
    fsync_tree(partial)
    if os.path.lexists(out) and overwrite:
        old = out.with_name(f".{out.name}.old-{os.getpid()}")
        os.replace(out, old)
        os.replace(partial, out)
        shutil.rmtree(old)  # the finished run the caller asked to replace
    else:
        try:
            rename_no_replace(partial, out)
        except FileExistsError:
            raise ConfigError(f"output directory {str(out)!r} already holds a finished "
                              f"run; choose another --out or delete it") from None
    _fsync(_first_existing(out.parent), directory=True)
    return out


@contextmanager
def atomic_run_dir(out: str | Path, *, overwrite: bool = False) -> Iterator[Path]:
    """Claim ``out``, yield a new empty temporary directory of this run to fill; on success
    rename it to ``out``.

    If the body raises (or is interrupted), the temporary directory (created here, in this
    run) is removed and ``out`` is left as it was. The claim is released either way.
    Example::

        with atomic_run_dir(out) as tmp:
            (tmp / "summary.json").write_text(text)
    """
    out = check_destination(out, overwrite=overwrite)
    try:
        try:
            tmp = temp_sibling(out)
        except OSError as exc:
            raise ConfigError(f"cannot create output directory {str(out)!r}: "
                              f"{exc.strerror}") from exc
        try:
            yield tmp
            commit(tmp, out, overwrite=overwrite)
        finally:
            shutil.rmtree(tmp, ignore_errors=True)  # gone already if committed
    finally:
        release(out)


def default_run_dir(command: str, name: str | None = None) -> Path:
    """The default run directory ``runs/<command>[-<name>]-<YYYYmmdd-HHMMSS>`` (local time).

    ``name`` (a scenario name, :func:`rh2_sim.user_inputs.check_run_name`) must keep it one
    directory directly under ``runs/``; :class:`ConfigError` otherwise."""
    stem = "-".join(p for p in (command, name, time.strftime("%Y%m%d-%H%M%S")) if p)
    out = Path("runs") / stem
    if out.parent != Path("runs") or "\0" in stem or len(stem) > 255:
        raise ConfigError(f"the run name {stem!r} would leave runs/; give the scenario a "
                          f"plain name or an explicit --out")
    return out
