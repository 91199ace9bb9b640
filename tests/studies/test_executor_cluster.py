"""The same study on a Dask LocalCluster equals the local run; bad addresses fail fast."""

import time

import distributed  # the test extra installs dask[distributed]
import pyarrow.parquet as pq
import pytest

from rh2_sim.errors import ConfigError
from rh2_sim.studies.executor import open_executor
from rh2_sim.studies.robustness.montecarlo import run_montecarlo
from rh2_sim.studies.robustness.study import McStudy

UNREACHABLE_FAIL_S = 10.0
"""An unreachable scheduler must be reported within this wall time [s]."""


def test_cluster_result_equals_local(tmp_path):
    study = McStudy(samples=4, batch_size=2, pre_roll_s=0.05, duration_s=0.15)
    with open_executor(workers=1) as ex:
        run_montecarlo(study, tmp_path / "local", ex)
    with distributed.LocalCluster(host="127.0.0.1", n_workers=2, threads_per_worker=1,
                                  processes=True, dashboard_address=None) as cluster:
        with open_executor(cluster.scheduler_address) as ex:
            run_montecarlo(study, tmp_path / "dask", ex)
    local = pq.read_table(tmp_path / "local" / "results.parquet")
    assert pq.read_table(tmp_path / "dask" / "results.parquet").equals(local)


def test_unreachable_scheduler_fails_fast_with_the_address():
    start = time.perf_counter()
    with pytest.raises(ConfigError, match="127.0.0.1:9"):
        with open_executor("tcp://127.0.0.1:9", connect_timeout_s=2.0):
            pass
    assert time.perf_counter() - start < UNREACHABLE_FAIL_S
