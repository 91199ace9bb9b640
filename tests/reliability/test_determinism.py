"""Same inputs and seed → bit-identical summary.json and arrays (with bus faults on).

Every summary is compared whole but for its run blocks, ``provenance`` and ``timing``
(:data:`rh2_sim.provenance.RUN_BLOCKS`, docs/outputs.md), which must be all that differs.
"""

from __future__ import annotations

import json

import numpy as np

from rh2_sim.cli import main
from rh2_sim.planning import load_scenario
from rh2_sim.provenance import RUN_BLOCKS, without_run_blocks
from rh2_sim.studies.executor import open_executor
from rh2_sim.studies.robustness.montecarlo import run_montecarlo
from rh2_sim.studies.robustness.study import McStudy

JOINT_FAULTS = """
[run]
duration_s = 0.1
pre_roll_s = 0.05
[faults]
sensor_frame_loss = 0.2
command_frame_loss = 0.05
sensor_jitter_s = 0.001
encoder_outages_s = [[0.06, 0.02]]
"""
WALK_FAULTS = """
[faults]
sensor_frame_loss = 0.05
command_frame_loss = 0.05
sensor_jitter_s = 0.0004
encoder_outages_s = [[0.9, 0.05]]
encoder_outage_joints = ["right_ankle_pitch"]
"""


def _same_but_run_blocks(a, b):
    """The summaries ``a`` and ``b`` (paths) are identical, to the last bit of every
    number, once the run blocks (which both have) are dropped."""
    first, second = (json.loads(p.read_text()) for p in (a, b))
    assert set(RUN_BLOCKS) <= set(first) and set(RUN_BLOCKS) <= set(second)
    assert json.dumps(without_run_blocks(first)) == json.dumps(without_run_blocks(second))
    return first, second


def _same_npz(a, b):
    with np.load(a) as x, np.load(b) as y:
        assert sorted(x.files) == sorted(y.files)
        for k in x.files:
            np.testing.assert_array_equal(x[k], y[k], err_msg=k)


def test_joint_twice_gives_identical_summary_and_arrays(tmp_path, capsys):
    scenario = tmp_path / "faulty.toml"
    scenario.write_text(JOINT_FAULTS)
    runs = [tmp_path / "a", tmp_path / "b"]
    for out in runs:
        assert main(["joint", "--scenario", str(scenario), "--controller", "pidff,ipid",
                     "--out", str(out)]) == 0
    _same_but_run_blocks(runs[0] / "summary.json", runs[1] / "summary.json")
    _same_npz(runs[0] / "arrays.npz", runs[1] / "arrays.npz")
    with np.load(runs[0] / "arrays.npz") as z:
        assert not z["sample_valid"].all() and not z["command_delivered"].all()


def test_walk_twice_gives_identical_summary_and_arrays(tmp_path, capsys):
    scenario = tmp_path / "faulty.toml"
    scenario.write_text(WALK_FAULTS)
    runs = [tmp_path / "a", tmp_path / "b"]
    for out in runs:
        assert main(["walk", str(scenario), "--out", str(out)]) == 0
    assert (runs[0] / "scenario.toml").read_bytes() == (runs[1] / "scenario.toml").read_bytes()
    # the resolved copy in the run directory loads back to the scenario that ran
    assert load_scenario(runs[0] / "scenario.toml") == load_scenario(scenario)
    first, second = _same_but_run_blocks(runs[0] / "summary.json", runs[1] / "summary.json")
    assert set(first["timing"]) == {"sim_time_s", "wall_time_s", "realtime_factor"}
    assert first["timing"]["sim_time_s"] == second["timing"]["sim_time_s"]
    for name in ("joints.npz", "bodies.npz", "plan.npz"):
        _same_npz(runs[0] / name, runs[1] / name)


def test_montecarlo_summary_is_bit_identical_across_worker_counts(tmp_path):
    study = McStudy(samples=6, batch_size=2, pre_roll_s=0.05, duration_s=0.1)
    for workers in (1, 2):
        with open_executor(workers=workers) as ex:
            run_montecarlo(study, tmp_path / f"w{workers}", ex, progress=False)
    _same_but_run_blocks(tmp_path / "w1" / "summary.json", tmp_path / "w2" / "summary.json")
