"""The walk study through an executor into the resumable batch store (as the Monte Carlo
study, :mod:`rh2_sim.studies.robustness.montecarlo`): missing batches submitted to local
processes or Dask, each written when it finishes, then ``results.parquet`` (batches in
index order), ``summary.json``, the figures, and the directory renamed into place."""

from __future__ import annotations

import json
import time
from collections.abc import Callable
from concurrent.futures import FIRST_COMPLETED, Executor, Future, wait
from pathlib import Path

import pyarrow.parquet as pq

from rh2_sim.progress import progress_bar
from rh2_sim.provenance import provenance as take_provenance
from rh2_sim.studies.batch_store import BatchStore
from rh2_sim.studies.robustness.report import with_units
from rh2_sim.studies.walk_study.report import plot_figures, results_units, summarize
from rh2_sim.studies.walk_study.study import WalkStudy, run_batch

__all__ = ["run_walk_study"]


def run_walk_study(study: WalkStudy, out: str | Path, executor: Executor, *,
                   resume: bool = False, progress: bool | None = None,
                   on_batch: Callable[[int], None] | None = None,
                   max_in_flight: int | None = None, provenance: dict | None = None) -> dict:
    """Run (or finish, with ``resume``) ``study`` into ``out``; return the summary. The
    arguments are :func:`~rh2_sim.studies.robustness.montecarlo.run_montecarlo`'s."""
    provenance = take_provenance() if provenance is None else provenance
    rd = BatchStore.open(out, study.manifest(), resume=resume)
    try:
        done = rd.done(rows=lambda k: len(study.batch_indices(k)) * len(study.controllers))
        todo = [k for k in range(study.n_batches) if k not in done]
        n_done = sum(len(study.batch_indices(k)) for k in done)
        bar, task = progress_bar("walk study", study.samples, completed=n_done, unit="walks",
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
                    rd.write_batch(k, fut.result())
                    bar.advance(task, len(study.batch_indices(k)))
                    if on_batch is not None:
                        on_batch(k)
        wall_s = time.perf_counter() - t0
        table = rd.read_batches(range(study.n_batches))
        pq.write_table(with_units(table, results_units(table.column_names)),
                       rd.partial / "results.parquet")
        per = summarize(table, study.controllers)
        summary = {"controllers": per, "walks": study.samples, "seed": study.seed,
                   "scenario": study.scenario.name, "scenario_path": study.scenario_path,
                   "batches": study.n_batches,
                   "batch_size": study.batch_size,
                   "definitions": {
                       "fell": "a fall criterion violated (trunk tilt, foreign floor "
                               "contact, stance slip; rh2_sim.walk.falls)",
                       "sub_degree": "did not fall and every ankle's max |error| over the "
                                     "maneuver < 1 deg",
                       "worst_ankle_deg": "the largest ankle max |error| over the maneuver "
                                          "[deg]"},
                   "provenance": provenance,
                   "timing": {"wall_time_s": wall_s, "batches_run": len(todo),
                              "batches_resumed": len(done)}}
        rd.write_text("summary.json", json.dumps(summary, indent=2) + "\n")
        run_info = {"provenance": provenance, "timing": summary["timing"]}
        rd.write_text("run.json", json.dumps(run_info, indent=2) + "\n")
        plot_figures(table, study.controllers, rd.partial)
        rd.finish()
        return summary
    finally:
        rd.close()
