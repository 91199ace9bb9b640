"""The Monte Carlo robustness study (paper Sec. 5.1, Fig. 6).

- :mod:`~rh2_sim.studies.robustness.sampling`: the draws of one sample from the master seed
  (truncated normals over a stability domain, uniform signal ranges);
- :mod:`~rh2_sim.studies.robustness.study`: the study definition (:class:`McStudy`) and one
  batch of it (:func:`run_batch`, run in a worker process);
- :mod:`~rh2_sim.studies.robustness.montecarlo`: the batches through an executor into the
  resumable batch store, then ``results.parquet``, ``summary.json`` and Fig. 6
  (:func:`run_montecarlo`);
- :mod:`~rh2_sim.studies.robustness.report`: the summary and Fig. 6.

What it shares with the stability-domain study (:mod:`rh2_sim.studies.domain`) lives in
``studies/``: one joint case (:mod:`rh2_sim.studies.joint_case`), a batch of cases × controllers
in one model (:mod:`rh2_sim.studies.joint_case_batch`) and the controllers' gains and model
(:mod:`rh2_sim.studies.joint_case_setup`).
"""

from rh2_sim.studies.robustness.montecarlo import run_montecarlo
from rh2_sim.studies.robustness.report import fig6_figure, plot_fig6, summarize
from rh2_sim.studies.robustness.sampling import McDistribution, SignalRanges, draw_sample
from rh2_sim.studies.robustness.study import McStudy, run_batch

__all__ = [
    "McDistribution",
    "McStudy",
    "SignalRanges",
    "draw_sample",
    "fig6_figure",
    "plot_fig6",
    "run_batch",
    "run_montecarlo",
    "summarize",
]
