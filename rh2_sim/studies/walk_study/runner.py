"""The walk study through an executor into the resumable batch store (as the Monte Carlo
study, :mod:`rh2_sim.studies.robustness.montecarlo`): missing batches submitted to local
processes or Dask, each written when it finishes, then ``results.parquet`` (batches in
index order), ``summary.json``, the figures, and the directory renamed into place."""

from __future__ import annotations

import json
from collections.abc import Callable
from concurrent.futures import Executor
from pathlib import Path

import pyarrow.parquet as pq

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
        timing = rd.run_missing(study, run_batch, executor, label="walk study", unit="walks",
                                progress=progress, on_batch=on_batch,
                                max_in_flight=max_in_flight)
        table = rd.read_batches(range(study.n_batches))
        pq.write_table(with_units(table, results_units(table.column_names)),
                       rd.partial / "results.parquet")
        per = summarize(table, study.controllers)
        summary = {"controllers": per, "walks": study.samples, "seed": study.seed,
                   "scenario": study.scenario.name, "scenario_path": study.scenario_path,
                   "batches": study.n_batches,
                   "batch_size": study.batch_size,
                   "batched": study.batched,
                   "definitions": {
                       "fell": "a fall criterion violated (trunk tilt, foreign floor "
                               "contact, stance slip; rh2_sim.walk.falls)",
                       "sub_degree": "did not fall and every ankle's max |error| over the "
                                     "maneuver < 1 deg",
                       "worst_ankle_deg": "the largest ankle max |error| over the maneuver "
                                          "[deg]"},
                   "provenance": provenance,
                   "timing": timing}
        rd.write_text("summary.json", json.dumps(summary, indent=2) + "\n")
        run_info = {"provenance": provenance, "timing": summary["timing"]}
        rd.write_text("run.json", json.dumps(run_info, indent=2) + "\n")
        plot_figures(table, study.controllers, rd.partial)
        rd.finish()
        return summary
    finally:
        rd.close()
