"""The compiled drivers' command (rh2_sim.plant.native_command) is Plant.set_command, bit
for bit: the same r, ṙ, u_ff in MuJoCo's ``ctrl`` and in the triplets handed to the bus."""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from rh2_sim.params import ActuatorParams, BusParams, JointFixtureParams
from rh2_sim.plant import build_fixture, native_command


def _plant():
    """Three rows with different gear ratios and driver gains."""
    base = ActuatorParams()
    acts = [base, replace(base, gear=replace(base.gear, ratio=50.0)),
            replace(base, gear=replace(base.gear, ratio=170.0),
                    drive=replace(base.drive, natural_frequency_hz=25.0))]
    buses = [BusParams(sensor_delay_s=0.0, actuator_delay_s=0.0, cycle_s=2.4e-3)] * 3
    plant = build_fixture([JointFixtureParams(actuator=a) for a in acts], buses)
    plant.reset(0.0)
    return plant


def test_the_compiled_command_writes_the_controls_of_set_command_bit_for_bit():
    fast, slow = _plant(), _plant()
    assert not np.array_equal(fast.law.gear_ratio[0], fast.law.gear_ratio[1])
    parts = np.zeros((3, *fast.shape))
    writer = fast.command_writer(parts)
    assert writer is not None  # built where this suite runs
    rng = np.random.default_rng(0)
    for _ in range(200):
        parts[...] = rng.normal(0.0, 1.0, parts.shape) * np.array([0.3, 3.0, 300.0])[:, None,
                                                                                    None]
        parts[rng.random(parts.shape) < 0.05] = -0.0
        writer.write()
        slow.set_command(parts[0], parts[1], parts[2])
        assert np.array_equal(fast.data.ctrl.view(np.uint64), slow.data.ctrl.view(np.uint64))
        assert np.array_equal(writer.triplets.view(np.uint64),
                              slow.command_triplets().view(np.uint64))
    assert np.any(slow.data.ctrl != 0.0)


def test_rh2_sim_native_0_gives_no_compiled_command(monkeypatch):
    plant = _plant()
    monkeypatch.setenv("RH2_SIM_NATIVE", "0")
    native_command._library.cache_clear()
    try:
        assert plant.command_writer(np.zeros((3, *plant.shape))) is None
    finally:
        monkeypatch.undo()
        native_command._library.cache_clear()
    assert plant.command_writer(np.zeros((3, *plant.shape))) is not None


def test_a_buffer_it_cannot_read_in_place_gives_no_compiled_command():
    plant = _plant()
    assert plant.command_writer(np.zeros((3, *plant.shape), dtype=np.float32)) is None
    assert plant.command_writer(np.zeros((3, 2, *plant.shape))[:, 0]) is None  # strided


def test_the_link_reader_reads_link_position_and_tests_for_runaways_as_numpy():
    plant = _plant()
    reader = plant.link_reader(100.0, 1000.0)
    assert reader is not None
    qpos, qvel = plant.data.qpos, plant.data.qvel
    rng = np.random.default_rng(2)
    for case in range(60):
        qpos[:] = rng.normal(0.0, 1.0, qpos.shape)
        qvel[:] = rng.normal(0.0, 10.0, qvel.shape)
        if case % 3 == 1:  # one link past a limit, or NaN
            bad = [150.0, -101.0, np.nan][case % 9 // 3]
            qpos[plant._link_qpos_i[case % plant._link_qpos_i.size]] = bad
        if case % 3 == 2:
            qvel[plant._link_dof_i[case % plant._link_dof_i.size]] = [2000.0, np.nan, -1e3][
                case % 9 // 3]
        calm = reader.read()
        link, velocity = plant.link_position(), plant.link_velocity()
        assert np.array_equal(reader.link.view(np.uint64), link.view(np.uint64))
        expected = np.max(np.abs(link)) <= 100.0 and np.max(np.abs(velocity)) <= 1000.0
        assert bool(calm) == bool(expected), case


def test_the_state_recorder_records_the_plant_s_readings_bit_for_bit():
    base = ActuatorParams()
    acts = [base, replace(base, gear=replace(base.gear, ratio=50.0),
                          drive=replace(base.drive, integral_ratio=0.0))]
    buses = [BusParams(sensor_delay_s=0.0, actuator_delay_s=0.0, cycle_s=2.4e-3)] * 2
    plant = build_fixture([JointFixtureParams(actuator=a) for a in acts], buses)
    plant.reset(0.0)
    assert not plant._has_integrator.all()  # one drive without an integral term
    n_tick, block = 7, 3
    motor, current, spring = (np.full((n_tick, *plant.shape), np.nan) for _ in range(3))
    law = tuple(np.full((block, *plant.shape), np.nan) for _ in range(3))
    rec = plant.state_recorder(motor, current, spring, law)
    assert rec is not None
    rng = np.random.default_rng(3)
    data = plant.data
    for k in range(n_tick):
        for a in (data.qpos, data.qvel, data.act, data.ten_length):
            a[:] = rng.normal(0.0, 3.0, a.shape)
        rec.record(k, k % block)
        expected = (plant.motor_position() / plant.gear_ratio, plant.current_a(),
                    plant.spring_torque_nm())
        for got, want in zip((motor[k], current[k], spring[k]), expected, strict=True):
            assert np.array_equal(got.view(np.uint64), want.view(np.uint64))
        for got, want in zip((a[k % block] for a in law), plant.driver_law_inputs(),
                             strict=True):
            assert np.array_equal(got.view(np.uint64), want.view(np.uint64))


def test_no_state_recorder_where_the_plant_needs_more_than_the_kernel_does():
    base = ActuatorParams()
    buses = [BusParams(sensor_delay_s=0.0, actuator_delay_s=0.0, cycle_s=2.4e-3)]
    shape = (5, 1, 1)
    for act in (replace(base, backlash_rad=3e-4),
                replace(base, encoder=replace(base.encoder, motor_counts_per_rev=2000))):
        plant = build_fixture([JointFixtureParams(actuator=act)], buses)
        rows = tuple(np.zeros(shape) for _ in range(6))
        assert plant.state_recorder(*rows[:3], rows[3:]) is None
