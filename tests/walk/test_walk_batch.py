"""Batched walks (issue 14): a walk in a batch records what it records alone, bit for bit;
fallen walks stop; mismatched batches are refused."""

from __future__ import annotations

from dataclasses import fields, replace

import numpy as np
import pytest

from rh2_sim.errors import ConfigError
from rh2_sim.params.disturbances import PlantErrors
from rh2_sim.planning import load_scenario, plan_gait
from rh2_sim.walk import WalkConfig, run_walk
from rh2_sim.walk.batch import run_walk_batch
from rh2_sim.walk.falls import FallCriteria

SHORT_S = 0.24
"""Simulated time of each walk here [s] (100 control ticks): enough for the bus delays,
the controllers' filters and the springs' gravity deflection to matter."""


@pytest.fixture(scope="module")
def plan_and_configs():
    sc = load_scenario("gaits/acyclic_step.toml")
    plan = plan_gait(sc)
    scenarios = [
        sc,
        replace(sc, bus=replace(sc.bus, sensor_delay_s=0.0016, actuator_delay_s=0.0048,
                                encoder_noise_rad=7e-5),
                plant=PlantErrors(payload_kg=2.0, payload_offset_m=(0.02, 0.0, 0.05),
                                  floor_friction=0.8, stiffness_scale=0.9,
                                  friction_scale=1.2)),
        replace(sc, bus=replace(sc.bus, sensor_delay_s=0.0016, actuator_delay_s=0.004),
                plant=PlantErrors(payload_kg=1.0, friction_scale=0.8)),
    ]
    configs = [WalkConfig(scenario=s, noise_seed=3 + i) for i, s in enumerate(scenarios)]
    return plan, configs


def _assert_same(one, batched, n: int) -> None:
    for name in [f.name for f in fields(one.joints)]:
        a, b = getattr(one.joints, name)[:n], getattr(batched.joints, name)
        assert a.shape == b.shape, name
        assert np.array_equal(a, b), name
    for rec_one, rec_b in ((one.bodies, batched.bodies), (one.sensors, batched.sensors)):
        for name, value in rec_one.arrays().items():
            if value.dtype.kind == "U":
                continue
            assert np.array_equal(value[:n], rec_b.arrays()[name], equal_nan=True), name


def test_a_walk_in_a_batch_is_the_walk_alone(plan_and_configs):
    plan, configs = plan_and_configs
    batch = run_walk_batch(configs, plan, threads=2, stop_s=SHORT_S)
    for config, got in zip(configs, batch, strict=True):
        alone = run_walk(config, plan, stop_s=SHORT_S)
        assert alone.joints.time_s.size == got.joints.time_s.size == 100
        _assert_same(alone, got, alone.joints.time_s.size)
        assert got.diverged == alone.diverged
    # the draws differ, so the walks do: the comparison above is not of equal walks
    assert not np.array_equal(batch[0].joints.link_rad, batch[1].joints.link_rad)


def test_fallen_walks_stop_and_keep_their_rows(plan_and_configs):
    plan, configs = plan_and_configs
    alone = [run_walk(c, plan, stop_s=SHORT_S) for c in configs]
    peaks = sorted(float(r.bodies.trunk_tilt_rad.max()) for r in alone)
    limit = 0.5 * (peaks[0] + peaks[1])  # the least-tilted walk never exceeds it
    batch = run_walk_batch(configs, plan, stop_s=SHORT_S,
                           criteria=FallCriteria(max_trunk_tilt_rad=limit))
    stopped = 0
    for one, got in zip(alone, batch, strict=True):
        over = np.flatnonzero(one.bodies.trunk_tilt_rad > limit)
        n = int(over[0]) + 1 if over.size else one.joints.time_s.size
        stopped += bool(over.size)
        assert got.joints.time_s.size == got.bodies.trunk_tilt_rad.size == n
        _assert_same(one, got, n)
        # a stopped walk's physics did not advance past its last recorded tick
        ticks_stepped = n - 1 if over.size else n
        assert got.legs.plant.data.time == pytest.approx(ticks_stepped * config_cycle(configs[0]))
    assert stopped == 2


def config_cycle(config: WalkConfig) -> float:
    return config.scenario.timing.control_dt_s


def test_a_batch_shares_its_controller(plan_and_configs):
    plan, configs = plan_and_configs
    other = WalkConfig(scenario=configs[0].scenario, controller="pid")
    with pytest.raises(ConfigError, match="controller"):
        run_walk_batch([configs[0], other], plan, stop_s=SHORT_S)


def test_a_batch_refuses_what_it_does_not_simulate():
    """The batched loop replays the plan with the paper's drives: a stabilizer, the thermal
    model or a per-step plant option is refused in one line, never silently dropped."""
    from rh2_sim.params.thermal import ThermalConditions

    scenario = load_scenario("gaits/acyclic_step.toml")
    plan = plan_gait(scenario)
    for config in (WalkConfig(scenario=scenario, stabilizer=True),
                   WalkConfig(scenario=scenario, thermal=ThermalConditions())):
        with pytest.raises(ConfigError, match="stabilizer or the thermal model"):
            run_walk_batch([config], plan, stop_s=SHORT_S)
    mu = replace(scenario, plant=PlantErrors(load_friction_coefficient=0.05))
    with pytest.raises(ConfigError, match="load-dependent friction"):
        run_walk_batch([WalkConfig(scenario=mu)], plan, stop_s=SHORT_S)
