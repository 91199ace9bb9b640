"""Monte Carlo study: determinism, resume, divergence handling and outputs (short runs)."""

import json

import numpy as np
import pyarrow.parquet as pq
import pytest

from rh2_sim.control import DriveCommand
from rh2_sim.errors import ConfigError
from rh2_sim.provenance import without_run_blocks
from rh2_sim.studies.executor import open_executor
from rh2_sim.studies.joint_case import make_case
from rh2_sim.studies.joint_case_batch import simulate_cases
from rh2_sim.studies.robustness.montecarlo import run_montecarlo
from rh2_sim.studies.robustness.study import McStudy, run_batch

SHORT = dict(pre_roll_s=0.05, duration_s=0.15)
"""Tests check bookkeeping, not control quality: 0.2 s of closed loop per sample."""


def _study(**kw):
    return McStudy(**{**dict(samples=6, batch_size=2, **SHORT), **kw})


def _table(path):
    return pq.read_table(path / "results.parquet")


class _Interrupt(Exception):
    pass


def test_rows_are_bit_identical_whatever_their_batch():
    study = _study()
    whole = run_batch(_study(batch_size=6), 0)
    parts = [run_batch(study, k) for k in range(study.n_batches)]
    for name in ("sample", "j_tot", "mean_abs_error_rad", "A_u", "T_ca", "noise_seed"):
        joined = np.concatenate([p.column(name).to_numpy() for p in parts])
        np.testing.assert_array_equal(joined, whole.column(name).to_numpy(), err_msg=name)


def test_same_result_with_one_or_two_workers_and_after_resume(tmp_path):
    study = _study()
    with open_executor(workers=1) as ex:
        run_montecarlo(study, tmp_path / "a", ex)
    with open_executor(workers=2) as ex:
        run_montecarlo(study, tmp_path / "b", ex)
    seen = []

    def stop_after_two(k):
        seen.append(k)
        if len(seen) == 2:
            raise _Interrupt

    with pytest.raises(_Interrupt), open_executor(workers=1) as ex:
        run_montecarlo(study, tmp_path / "c", ex, on_batch=stop_after_two, max_in_flight=1)
    assert not (tmp_path / "c").exists() and (tmp_path / "c.partial").exists()
    with open_executor(workers=2) as ex:
        run_montecarlo(study, tmp_path / "c", ex, resume=True)
    run = json.loads((tmp_path / "c" / "run.json").read_text())
    assert run["timing"] == {**run["timing"], "batches_run": study.n_batches - 2,
                             "batches_resumed": 2}
    ref = _table(tmp_path / "a")
    assert ref.num_rows == study.samples * len(study.controllers)
    assert _table(tmp_path / "b").equals(ref)
    assert _table(tmp_path / "c").equals(ref)
    a = without_run_blocks(json.loads((tmp_path / "a" / "summary.json").read_text()))
    for d in "bc":
        assert without_run_blocks(json.loads((tmp_path / d / "summary.json").read_text())) == a


def test_outputs_and_summary_keys(tmp_path):
    study = _study(samples=4)
    with open_executor(workers=1) as ex:
        summary = run_montecarlo(study, tmp_path / "r", ex)
    for name in study.controllers:
        s = summary["controllers"][name]
        assert {"valid_fraction", "median_j_tot", "p95_j_tot", "diverged_fraction"} <= set(s)
        assert 0.0 <= s["valid_fraction"] <= 1.0
    t = _table(tmp_path / "r")
    assert {"R_m", "f_t", "A_u", "f_d", "noise_seed", "j_tot", "saturation_fraction",
            "diverged", "valid"} <= set(t.column_names)
    j = t.column("j_tot").to_numpy()
    np.testing.assert_array_equal(t.column("valid").to_numpy(), j <= study.valid_j_tot)
    assert (tmp_path / "r" / "fig6.png").read_bytes()[:4] == b"\x89PNG"
    assert not (tmp_path / "r" / "batches").exists()


def test_resume_refuses_a_different_study_and_a_fresh_run_an_old_partial(tmp_path):
    with pytest.raises(_Interrupt), open_executor(workers=1) as ex:
        run_montecarlo(_study(), tmp_path / "r", ex, on_batch=lambda k: (_ for _ in ()).throw(
            _Interrupt()), max_in_flight=1)
    with open_executor(workers=1) as ex:
        with pytest.raises(ConfigError, match="differs in seed"):
            run_montecarlo(_study(seed=1), tmp_path / "r", ex, resume=True)
        with pytest.raises(ConfigError, match="--resume"):
            run_montecarlo(_study(), tmp_path / "r", ex)
        with pytest.raises(ConfigError, match="nothing to resume"):
            run_montecarlo(_study(), tmp_path / "other", ex, resume=True)


class _BlowsUp:
    """Sends the reference; on row 1 a NaN set-point from t = 0.1 s (a diverged estimator)."""

    name = "blows_up"

    def reset(self, shape, dt_s):
        self.shape = shape

    def step(self, obs):
        v = np.broadcast_to(obs.ref_actuated.position_rad, self.shape).astype(float)
        if obs.time_s >= 0.1:
            v[1] = np.nan
        zero = np.zeros(self.shape)
        return DriveCommand(v, zero, zero)


def test_a_diverged_row_is_flagged_and_leaves_the_others_alone():
    cases = [make_case({"A_u": 0.05}), make_case({"A_u": 0.05, "J_l": 0.25})]
    both = simulate_cases(cases, [_BlowsUp()], [1, 2], pre_roll_s=0.05, duration_s=0.2)
    assert both.diverged[0].tolist() == [False, True]
    assert np.isinf(both.j_tot[0, 1]) and np.isfinite(both.j_tot[0, 0])
