"""The walk study (issue 14): many walks of one scenario, each with its own draw of actuator,
bus and robot parameters, simulated in batches (:mod:`rh2_sim.walk.batch`).

- :mod:`~rh2_sim.studies.walk_study.sampling`: one walk's draw from the master seed;
- :mod:`~rh2_sim.studies.walk_study.study`: the study definition (:class:`WalkStudy`) and
  one batch of it (:func:`run_batch`, run in a worker process);
- :mod:`~rh2_sim.studies.walk_study.metrics`: one walk's row;
- :mod:`~rh2_sim.studies.walk_study.runner`: batches through an executor into the
  resumable batch store, then ``results.parquet``, ``summary.json`` and the figures;
- :mod:`~rh2_sim.studies.walk_study.report`: the summary and the figures.
"""

from rh2_sim.studies.walk_study.runner import run_walk_study
from rh2_sim.studies.walk_study.sampling import WalkDistribution, WalkDraw, draw_walk
from rh2_sim.studies.walk_study.study import WalkStudy, run_batch, walk_configs

__all__ = ["WalkDistribution", "WalkDraw", "WalkStudy", "draw_walk", "run_batch",
           "run_walk_study", "walk_configs"]
