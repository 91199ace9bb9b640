"""Walk study (issue 14): draws, rows whatever their batch, a row is its walk alone, resume,
replay (short walks: bookkeeping, not control quality)."""

from __future__ import annotations

import json
import math
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pyarrow.parquet as pq
import pytest

from rh2_sim.cli import main
from rh2_sim.errors import ConfigError
from rh2_sim.planning import load_scenario
from rh2_sim.studies.walk_study import (
    WalkDistribution,
    WalkStudy,
    draw_walk,
    run_batch,
    run_walk_study,
    walk_configs,
)
from rh2_sim.studies.walk_study.metrics import walk_row
from rh2_sim.studies.walk_study.study import study_plan
from rh2_sim.walk import run_walk
from rh2_sim.walk.legs import DRIVE_SCALES

SCENARIO = "gaits/acyclic_step.toml"
SHORT_S = 0.36
"""Simulated seconds per walk here (150 ticks)."""
JOINTS = ("a", "b")


@pytest.fixture(scope="module")
def scenario():
    return load_scenario(SCENARIO)


def _study(scenario, **kw):
    return WalkStudy(**{**dict(scenario=scenario, samples=3, batch_size=2,
                               max_duration_s=SHORT_S, scenario_path=SCENARIO,
                               distribution=WalkDistribution(push_n=(10.0, 20.0))), **kw})


def _draw(index, dist=None, seed=0):
    dist = WalkDistribution() if dist is None else dist
    return draw_walk(seed, index, dist, JOINTS, (0.002, 0.004), 5e-5, 0.0002,
                     [(1.0, 1.5), (2.0, 2.2)])


def test_draws_depend_on_seed_and_index_only_and_respect_their_ranges():
    assert _draw(3).values() == _draw(3).values()
    assert _draw(3).values() != _draw(4).values()
    assert _draw(3).values() != _draw(3, seed=1).values()
    for i in range(20):
        d = _draw(i, WalkDistribution(spread_percent=10.0, push_n=(5.0, 8.0)))
        for scales in d.drive_scales.values():
            assert set(scales) == set(DRIVE_SCALES)
            assert all(0.9 <= f <= 1.1 for f in scales.values())
        for delay in (d.sensor_delay_s, d.actuator_delay_s):  # on the physics-step grid
            assert abs(delay / 0.0002 - round(delay / 0.0002)) < 1e-9
        assert 5.0 <= abs(d.push_force_n) <= 8.0
        assert 1.0 <= d.push_start_s <= 1.5 or 2.0 <= d.push_start_s <= 2.2
        assert 0 <= d.payload_kg <= 3.0 and 0.5 <= d.floor_friction <= 1.0
    # Table 2 spreads: f_t's nominal sits on its bound, so it stays nominal
    assert all(s["f_t"] == 1.0 for s in _draw(0).drive_scales.values())
    assert _draw(0).push_force_n == 0.0  # no push asked


def test_rows_do_not_depend_on_the_batch_and_a_row_is_its_walk_alone(scenario):
    study = _study(scenario)
    parts = [run_batch(study, k) for k in range(study.n_batches)]
    whole = run_batch(_study(scenario, batch_size=3), 0)
    for name in whole.column_names:
        if name == "batch":
            continue
        joined = np.concatenate([p.column(name).to_numpy(zero_copy_only=False) for p in parts])
        got = whole.column(name).to_numpy(zero_copy_only=False)
        if got.dtype.kind == "f":
            np.testing.assert_array_equal(joined, got, err_msg=name)
        else:
            assert list(joined) == list(got), name
    assert set(whole.column("error").to_pylist()) == {""}
    plan = study_plan(study)
    config, draw = walk_configs(study, 2, "ipid", plan)
    alone = walk_row(run_walk(config, plan, drive_scales=draw.drive_scales,
                              stop_s=SHORT_S))
    row = {k: v[2] for k, v in whole.to_pydict().items()}
    for key, value in alone.items():
        assert row[key] == value or (math.isnan(value) and math.isnan(row[key])), key
    assert row["push_force_n"] != 0.0 and row["noise_seed"] == config.seed


class _Interrupt(Exception):
    pass


def test_resume_after_an_interrupt_gives_the_same_results_and_replay(scenario, tmp_path):
    study = _study(scenario, samples=2, batch_size=1)

    def stop(k):
        raise _Interrupt

    with pytest.raises(_Interrupt), ThreadPoolExecutor(1) as ex:
        run_walk_study(study, tmp_path / "s", ex, on_batch=stop, max_in_flight=1,
                       progress=False)
    assert not (tmp_path / "s").exists() and (tmp_path / "s.partial").exists()
    with pytest.raises(ConfigError, match="differs in"), ThreadPoolExecutor(1) as ex:
        run_walk_study(_study(scenario, seed=5), tmp_path / "s", ex, resume=True)
    with ThreadPoolExecutor(1) as ex:
        summary = run_walk_study(study, tmp_path / "s", ex, resume=True, progress=False)
    assert summary["timing"]["batches_resumed"] == 1
    table = pq.read_table(tmp_path / "s" / "results.parquet")
    for f in table.schema:  # every column says its unit
        assert f.metadata and f.metadata[b"unit"], f.name
    direct = [run_batch(study, k) for k in range(study.n_batches)]
    for name in ("walk", "noise_seed", "worst_knee_deg", "peak_current_a.left_knee"):
        joined = np.concatenate([p.column(name).to_numpy() for p in direct])
        np.testing.assert_array_equal(table.column(name).to_numpy(), joined, err_msg=name)
    written = json.loads((tmp_path / "s" / "summary.json").read_text())
    assert set(written["controllers"]["ipid"]) >= {"walks", "fell_fraction",
                                                   "sub_degree_fraction",
                                                   "median_worst_ankle_deg",
                                                   "p95_worst_ankle_deg"}
    assert written["batched"] is True
    for fig in ("success.png", "worst_ankle.png", "pairs.png"):
        assert (tmp_path / "s" / fig).is_file()
    # --replay: walk 1 alone, as a walk run directory
    out = tmp_path / "replay"
    assert main(["walk-study", "--replay", str(tmp_path / "s"), "1", "--out", str(out)]) == 0
    replayed = json.loads((out / "summary.json").read_text())
    assert replayed["noise_seed"] == table.column("noise_seed").to_pylist()[1]
    drawn = replayed["walk_study_draw"]["values"]
    assert drawn["T_ca"] == table.column("T_ca").to_pylist()[1]
    assert drawn["c.left_knee"] == table.column("c.left_knee").to_pylist()[1]


def test_a_batch_gives_its_memory_back_before_returning(scenario, monkeypatch):
    """A worker runs batch after batch: each returns its freed plants' memory to the
    system (else the worker's resident memory grows with the batches it has run)."""
    import rh2_sim.studies.walk_study.study as study_module

    calls = []
    monkeypatch.setattr(study_module, "release_freed_memory", lambda: calls.append(1))
    table = run_batch(_study(scenario, samples=1, batch_size=1, max_duration_s=0.024), 0)
    assert table.num_rows == 1 and calls == [1]


def test_a_walk_cut_at_its_fall_gives_the_row_the_batch_gives(scenario):
    """until_fall cuts a walk alone where the batched loop stops it: the same row."""
    from dataclasses import replace

    from rh2_sim.params.disturbances import Push
    from rh2_sim.studies.walk_study.study import until_fall
    from rh2_sim.walk.batch import run_walk_batch
    from rh2_sim.walk.config import WalkConfig

    plan = study_plan(_study(scenario))
    shove = Push(body="trunk", start_s=0.02, duration_s=0.1, force_n=(0.0, 900.0, 0.0))
    config = WalkConfig(scenario=replace(scenario, disturbances=(shove,)))
    batched = run_walk_batch([config], plan, stop_s=0.5)[0]
    alone = run_walk(config, plan, stop_s=0.5)
    cut = until_fall(alone)
    assert batched.time_s.size < alone.time_s.size  # it fell: the batch stopped it
    assert cut.time_s.size == batched.time_s.size
    for name, value in cut.joints.__dict__.items():
        if isinstance(value, np.ndarray):
            np.testing.assert_array_equal(value, getattr(batched.joints, name), err_msg=name)
    assert cut.bodies.trunk_tilt_rad.size == cut.sensors.ankle_force_n.shape[0] \
        == cut.plan_index.size == cut.time_s.size
    row, expected = walk_row(cut), walk_row(batched)
    for key, value in expected.items():
        assert row[key] == value or (math.isnan(value) and math.isnan(row[key])), key
    assert row["fell"]
    assert until_fall(run_walk(WalkConfig(scenario=scenario), plan, stop_s=0.2)).time_s.size \
        == round(0.2 / scenario.timing.control_dt_s)  # no fall: whole


def test_stabilized_walks_run_one_at_a_time_with_the_rows_of_each_walk_alone(scenario):
    """The stabilizer is not batched: a study of stabilized walks runs each alone (issue
    14 item 1: any walk of the walking issue)."""
    from dataclasses import replace

    from rh2_sim.studies.walk_study.study import until_fall

    stabilized = replace(scenario, stabilizer=replace(scenario.stabilizer, enabled=True))
    study = _study(stabilized, samples=2, batch_size=2)
    assert not study.batched and _study(scenario).batched
    table = run_batch(study, 0)
    assert set(table.column("error").to_pylist()) == {""}
    plan = study_plan(study)
    for i in range(2):
        config, draw = walk_configs(study, i, "ipid", plan)
        assert config.stabilizer_enabled
        alone = walk_row(until_fall(run_walk(config, plan, drive_scales=draw.drive_scales,
                                             stop_s=SHORT_S)))
        row = {k: v[i] for k, v in table.to_pydict().items()}
        for key, value in alone.items():
            assert row[key] == value or (math.isnan(value) and math.isnan(row[key])), key


def test_the_scenarios_other_plant_keys_stay_in_every_walk(scenario):
    from dataclasses import replace

    real = load_scenario("gaits/acyclic_step_real_actuators.toml")
    study = _study(real, samples=1, batch_size=1)
    assert not study.batched
    config, draw = walk_configs(study, 0, "ipid", study_plan(_study(scenario)))
    plant = config.scenario.plant
    assert plant == replace(real.plant, payload_kg=draw.payload_kg,
                            payload_offset_m=draw.payload_offset_m,
                            floor_friction=draw.floor_friction)
    assert plant.load_friction_coefficient == 0.05 and plant.backlash_rad == 3e-4
