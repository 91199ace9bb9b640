"""Atomic, resumable run directories for batched studies.

A study claims ``<out>`` (:mod:`rh2_sim.claims`: a second study on the same ``--out`` stops
at once), writes into the stable ``<out>.partial/`` (so that ``--resume`` finds it) and
renames it to ``<out>`` only when complete (:mod:`rh2_sim.run_directory`), so ``<out>`` either does
not exist or holds a finished study. Inside the partial directory:

- ``manifest.json``: the study definition; a resume must present the same one. The partial
  directory is created with its manifest in one rename, so a ``<out>.partial`` without a
  readable manifest is not one of ours and is never written into or deleted;
- ``batches/batch_<k>.parquet``: one file per finished batch, each written to a temporary
  name and renamed, so a file that exists is complete. A batch file that cannot be read
  back (truncated, corrupted) is reported on one line naming it and computed again.

After an interrupt, :meth:`BatchStore.open` with ``resume=True`` reopens the partial directory
and :meth:`BatchStore.done` tells which batches need not run again. Every refusal says how to
go on: ``--resume``, or which directory to delete.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import sys
import time
from collections.abc import Callable
from concurrent.futures import FIRST_COMPLETED, Executor, Future, wait
from pathlib import Path

import pyarrow as pa
import pyarrow.parquet as pq

from rh2_sim.claims import release
from rh2_sim.errors import ConfigError
from rh2_sim.progress import progress_bar
from rh2_sim.run_directory import (
    check_destination,
    commit,
    fsync_tree,
    partial_path,
    rename_no_replace,
    temp_sibling,
    write_atomic,
)

__all__ = ["BatchStore", "BatchedSamples"]

_BATCH = re.compile(r"batch_(\d{5})\.parquet")


def _canonical(manifest: dict) -> dict:
    return json.loads(json.dumps(manifest))


class BatchedSamples:
    """A study's samples in batches of ``batch_size`` (a mixin of the study dataclasses,
    which define ``samples`` and ``batch_size``); the last batch may be shorter."""

    samples: int
    batch_size: int

    @property
    def n_batches(self) -> int:
        return -(-self.samples // self.batch_size)

    def batch_indices(self, k: int) -> range:
        """Sample indices of batch ``k``."""
        return range(k * self.batch_size, min((k + 1) * self.batch_size, self.samples))


class BatchStore:
    """The partial directory of one study run (see module docstring)."""

    def __init__(self, out: Path):
        self.out = Path(out)
        self.partial = partial_path(self.out)
        self.batches = self.partial / "batches"

    @classmethod
    def open(cls, out: str | Path, manifest: dict, *, resume: bool = False) -> BatchStore:
        """Claim ``out`` and create (or, with ``resume``, reopen) its partial directory.
        The claim is held until :meth:`finish` or :meth:`close`."""
        rd = cls(check_destination(out))
        try:
            rd._open(_canonical(manifest), resume)
        except BaseException:
            rd.close()
            raise
        return rd

    def _open(self, manifest: dict, resume: bool) -> None:
        shown = repr(str(self.partial))
        if not os.path.lexists(self.partial):
            if resume:
                raise ConfigError(f"--resume: nothing to resume at {shown}; run without "
                                  f"--resume to start the study")
            self._create(manifest)
            return
        path = self.partial / "manifest.json"
        try:
            old = json.loads(path.read_text("utf-8"))
            if not isinstance(old, dict):
                raise ValueError("not a JSON object")
        except (OSError, ValueError) as exc:
            why = "has no manifest.json" if not path.is_file() else "has an unreadable " \
                "manifest.json"
            raise ConfigError(f"{shown} {why}, so it is no study that can resume; move or "
                              f"delete {shown} to start, or choose another --out") from exc
        diff = sorted(k for k in set(old) | set(manifest) if old.get(k) != manifest.get(k))
        if resume and diff:
            raise ConfigError(f"--resume: the study in {shown} differs in {', '.join(diff)}; "
                              f"rerun with its settings, or delete {shown} to start this one")
        if not resume:
            n = len(self._batch_files())
            if diff:
                raise ConfigError(f"{shown} holds an interrupted study with other settings "
                                  f"(differs in {', '.join(diff)}; {n} batches done); "
                                  f"finish it with its settings and --resume, or delete "
                                  f"{shown} to start this one")
            raise ConfigError(f"{shown} holds this study, interrupted ({n} batches done); "
                              f"finish it with --resume, or delete {shown} to start again")
        self.batches.mkdir(exist_ok=True)  # ours (its manifest says so)

    def _create(self, manifest: dict) -> None:
        """The partial directory appears with its manifest in one rename."""
        try:
            tmp = temp_sibling(self.out)
        except OSError as exc:
            raise ConfigError(f"cannot create output directory {str(self.out)!r}: "
                              f"{exc.strerror}") from exc
        try:
            (tmp / "batches").mkdir()
            write_atomic(tmp / "manifest.json", json.dumps(manifest, indent=2) + "\n")
            fsync_tree(tmp)
            rename_no_replace(tmp, self.partial)
        finally:
            shutil.rmtree(tmp, ignore_errors=True)  # created here; gone once renamed

    def batch_path(self, index: int) -> Path:
        return self.batches / f"batch_{index:05d}.parquet"

    def _batch_files(self) -> dict[int, Path]:
        if not self.batches.is_dir():
            return {}
        return {int(m.group(1)): p for p in self.batches.iterdir()
                if (m := _BATCH.fullmatch(p.name))}

    def done(self, rows: Callable[[int], int] | None = None) -> set[int]:
        """Indices of the batches already written and readable (with ``rows(k)`` rows, if
        given). A batch file that cannot be read back is reported on stderr, on one line
        naming it, and left out: its batch is computed again (and the file replaced)."""
        good = set()
        for k, path in sorted(self._batch_files().items()):
            try:
                n = pq.read_table(path).num_rows
                if rows is not None and n != rows(k):
                    raise ValueError(f"{n} rows instead of {rows(k)}")
            except (OSError, ValueError, pa.ArrowException) as exc:
                why = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
                print(f"rh2-sim: warning: --resume: batch file {str(path)!r} is unreadable "
                      f"({why}); computing batch {k} again", file=sys.stderr)
                continue
            good.add(k)
        return good

    def write_batch(self, index: int, table: pa.Table) -> None:
        """Write batch ``index`` atomically."""
        tmp = self.batches / f".batch_{index:05d}.tmp"
        pq.write_table(table, tmp)
        fd = os.open(tmp, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)
        os.replace(tmp, self.batch_path(index))

    def run_missing(self, study, run_batch: Callable, executor: Executor, *, label: str,
                    unit: str, progress: bool | None = None,
                    on_batch: Callable[[int], None] | None = None,
                    max_in_flight: int | None = None) -> dict:
        """Compute every batch of ``study`` not yet on disk (``study``: ``n_batches``,
        ``samples``, ``controllers``, ``batch_indices(k)``) with ``run_batch(study, k)`` on
        ``executor``, at most ``max_in_flight`` at a time (default: all), writing each as it
        finishes, with a progress bar (``label``, ``unit``) over the samples. Returns the
        summary's ``timing``: ``wall_time_s`` [s], ``batches_run``, ``batches_resumed``."""
        done = self.done(rows=lambda k: len(study.batch_indices(k)) * len(study.controllers))
        todo = [k for k in range(study.n_batches) if k not in done]
        n_done = sum(len(study.batch_indices(k)) for k in done)
        bar, task = progress_bar(label, study.samples, completed=n_done, unit=unit,
                                 enabled=progress)
        t0 = time.perf_counter()
        limit = max_in_flight or len(todo) or 1
        queue, running = list(todo), dict[Future, int]()
        with bar:
            while queue or running:
                while queue and len(running) < limit:
                    k = queue.pop(0)
                    running[executor.submit(run_batch, study, k)] = k
                finished, _ = wait(running, return_when=FIRST_COMPLETED)
                for fut in sorted(finished, key=running.__getitem__):
                    k = running.pop(fut)
                    self.write_batch(k, fut.result())
                    bar.advance(task, len(study.batch_indices(k)))
                    if on_batch is not None:
                        on_batch(k)
        return {"wall_time_s": time.perf_counter() - t0, "batches_run": len(todo),
                "batches_resumed": len(done)}

    def read_batches(self, indices) -> pa.Table:
        """The batches ``indices`` concatenated in that order."""
        return pa.concat_tables([pq.read_table(self.batch_path(k)) for k in indices])

    def write_text(self, name: str, text: str) -> Path:
        """Write ``name`` in the partial directory atomically; return its final path."""
        write_atomic(self.partial / name, text)
        return self.out / name

    def finish(self, keep_batches: bool = False) -> Path:
        """Rename the partial directory to ``out`` (the study is complete) and release the
        claim. Only the batch files are removed (``batches/`` too once empty)."""
        try:
            if not keep_batches:
                for path in self._batch_files().values():
                    path.unlink()
                try:
                    self.batches.rmdir()
                except OSError:  # something not ours is in there: keep it
                    pass
            return commit(self.partial, self.out)
        finally:
            self.close()

    def close(self) -> None:
        """Release the claim of ``out`` (the partial directory stays for ``--resume``)."""
        release(self.out)
