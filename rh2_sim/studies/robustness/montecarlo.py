"""The Monte Carlo robustness study (paper Sec. 5.1, Fig. 6): batches, resume, results.

:func:`run_montecarlo` submits the study's missing batches to a ``concurrent.futures``
executor (:func:`~rh2_sim.studies.executor.open_executor`: local processes or Dask), writes
each finished batch to the resumable batch store
(:class:`~rh2_sim.studies.batch_store.BatchStore`), and when all are there writes
``results.parquet`` (batches in index order), ``summary.json`` and ``fig6.png``, then
renames the directory into place. Results are a function of the
:class:`~rh2_sim.studies.robustness.study.McStudy` alone: the executor, the number of
workers, the order of completion and interruptions do not change them.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from concurrent.futures import Executor
from pathlib import Path

import pyarrow.parquet as pq

from rh2_sim.provenance import provenance as take_provenance
from rh2_sim.studies.batch_store import BatchStore
from rh2_sim.studies.robustness.report import RESULTS_UNITS, plot_fig6, summarize, with_units
from rh2_sim.studies.robustness.study import McStudy, run_batch

__all__ = ["run_montecarlo"]


def run_montecarlo(study: McStudy, out: str | Path, executor: Executor, *,
                   resume: bool = False, progress: bool | None = None,
                   on_batch: Callable[[int], None] | None = None,
                   max_in_flight: int | None = None,
                   provenance: dict | None = None) -> dict:
    """Run (or finish, with ``resume``) ``study`` into the directory ``out``.

    ``progress``: show a progress bar with ETA (default: only if stderr is a terminal).
    ``on_batch(k)`` is called after batch k is safely written (tests interrupt there).
    ``max_in_flight`` bounds the batches submitted at once (default: all).
    ``provenance``: the summary's provenance block (default: taken now). Its ``timing``
    block covers this invocation: wall time [s], batches run and batches found done.
    Returns the summary (also written to ``out/summary.json``).
    """
    provenance = take_provenance() if provenance is None else provenance
    rd = BatchStore.open(out, study.manifest(), resume=resume)
    try:
        return _run(study, rd, executor, progress, on_batch, max_in_flight, provenance)
    finally:
        rd.close()


def _run(study: McStudy, rd: BatchStore, executor: Executor, progress: bool | None,
         on_batch: Callable[[int], None] | None, max_in_flight: int | None,
         provenance: dict) -> dict:
    timing = rd.run_missing(study, run_batch, executor, label="Monte Carlo", unit="samples",
                            progress=progress, on_batch=on_batch, max_in_flight=max_in_flight)
    table = rd.read_batches(range(study.n_batches))
    pq.write_table(with_units(table, RESULTS_UNITS), rd.partial / "results.parquet")
    summary = summarize(table, study.controllers, study.valid_j_tot)
    summary.update(samples=study.samples, seed=study.seed, batches=study.n_batches,
                   window_s=[study.pre_roll_s, study.pre_roll_s + study.duration_s],
                   physics_step_s=study.physics_step_s, integrator=study.integrator,
                   definitions={
                       "j_tot": "mean|e| / mean|theta_d| over the window, e = theta_d - "
                                "theta_l; inf if diverged",
                       "valid": f"j_tot <= {study.valid_j_tot:g}",
                       "diverged": "runaway |theta_l| > 100 rad or non-finite metrics",
                   })
    summary["provenance"] = provenance
    summary["timing"] = timing
    rd.write_text("summary.json", json.dumps(summary, indent=2) + "\n")
    run_info = {"provenance": provenance, "timing": summary["timing"]}
    rd.write_text("run.json", json.dumps(run_info, indent=2) + "\n")
    plot_fig6(table, study.controllers, study.valid_j_tot, rd.partial / "fig6.png")
    rd.finish()
    return summary
