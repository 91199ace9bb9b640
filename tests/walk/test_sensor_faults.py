"""Bus faults on the IMU and ankle F/T frames (issue 13): jitter reads older samples, a
lost frame holds the previous reading and is flagged, the draws have their own stream."""

from __future__ import annotations

import numpy as np
import pytest

from rh2_sim.params import BusFaults, BusParams
from rh2_sim.planning import Scenario
from rh2_sim.planning.scenario import FaultsSpec
from rh2_sim.simulation.sensors import SensorFrameFaults, hold_lost_frames
from rh2_sim.walk import WalkConfig, run_walk
from tests.walk.test_sensors import dropped_robot

DT = 0.0002


def test_hold_lost_frames_keeps_the_last_delivered_reading():
    values = np.arange(5 * 4, dtype=float).reshape(5, 4)  # 5 ticks, values of frames 0 0 1 1
    frame_of_value = np.array([0, 0, 1, 1])
    valid = np.array([[True, True], [False, True], [False, False], [True, False],
                      [True, True]])
    held = hold_lost_frames(values, valid, frame_of_value)
    expected = values.copy()
    expected[1, :2] = values[0, :2]
    expected[2, :2] = values[0, :2]
    expected[2, 2:] = values[1, 2:]
    expected[3, 2:] = values[1, 2:]
    np.testing.assert_array_equal(held, expected)
    # tick 0 lost: nothing delivered yet, the standing robot's reading of tick 0 is held
    first = hold_lost_frames(values, np.array([[False, True]] * 2 + [[True, True]] * 3),
                             frame_of_value)
    np.testing.assert_array_equal(first[1, :2], values[0, :2])


def test_fault_draws_have_the_configured_rates():
    f = SensorFrameFaults(BusFaults(sensor_frame_loss=0.2, sensor_jitter_s=3 * DT), DT, 3,
                          np.random.default_rng(1))
    draws = [f.draw() for _ in range(6000)]
    extra = np.array([d[0] for d in draws])
    lost = np.array([d[1] for d in draws])
    assert lost.mean() == pytest.approx(0.2, abs=0.015)
    assert set(np.unique(extra)) == {0, 1, 2, 3}
    assert np.bincount(extra.ravel()) / extra.size == pytest.approx([0.25] * 4, abs=0.015)
    off = SensorFrameFaults(BusFaults(), DT, 3, np.random.default_rng(1))
    assert not off.any


def test_jitter_reads_the_frame_that_many_steps_older():
    """A robot dropped onto the floor (no controller): with extra delay e_f on frame f the
    reading at step s is the frame's undelayed (T_sc) reading of step s − e_f; the longer
    history does not change the T_sc readings (compared with a model without jitter)."""
    k_sc, jitter = 10, 4
    extra = np.array([1, 4, 2])  # IMU, left F/T, right F/T
    runs = {}
    for j in (0, jitter):
        bus = BusParams(sensor_delay_s=k_sc * DT, faults=BusFaults(sensor_jitter_s=j * DT))
        legs, sensors = dropped_robot(bus)
        base, late = [], []
        for _ in range(350):
            legs.plant.step(1)
            base.append(sensors.raw().copy())
            late.append(sensors.raw(extra_steps=extra if j else None).copy())
        runs[j] = (np.array(base), np.array(late), sensors.frame_of_value)
    base, late, frame_of = runs[jitter]
    np.testing.assert_array_equal(base, runs[0][0])
    assert np.ptp(base[:, 10:], axis=0).max() > 10.0  # the feet hit the floor: it moved
    for f, e in enumerate(extra):
        cols = frame_of == f
        np.testing.assert_array_equal(late[e:, cols], base[:-e, cols])


FAULTS = FaultsSpec(sensor_frame_loss=0.3, sensor_jitter_s=0.0004)
STOP_S = 1.6
"""The walks end at this simulation time (standing, weight shift, lift-off at 1.3 s)."""


@pytest.fixture(scope="module")
def walks(default_plan):
    """The default step with bus faults, once as it is and once with the sensor frames'
    part switched off (one plan for both)."""
    scenario = Scenario(faults=FAULTS)
    plan = default_plan(scenario)  # plan_gait(scenario): faults are not planned
    faulted = run_walk(WalkConfig(scenario=scenario), plan, stop_s=STOP_S)
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(SensorFrameFaults, "any", property(lambda self: False))
        encoders_only = run_walk(WalkConfig(scenario=scenario), plan, stop_s=STOP_S)
    return {"faults": faulted, "encoders_only": encoders_only}


def test_sensor_faults_leave_the_encoders_and_physics_alone(walks):
    """The encoders' fault draws (and so every joint and body result) are those of the
    same faults without the sensor part: the sensor frames draw from their own stream."""
    faulted, encoders_only = walks["faults"], walks["encoders_only"]
    for name in ("link_rad", "encoder_rad", "sample_valid", "current_a"):
        np.testing.assert_array_equal(getattr(faulted.joints, name),
                                      getattr(encoders_only.joints, name), err_msg=name)
    np.testing.assert_array_equal(faulted.bodies.com_m, encoders_only.bodies.com_m)
    assert not faulted.joints.sample_valid.all()  # the encoders did see their faults


def test_lost_frames_are_flagged_and_held(walks):
    s = walks["faults"].sensors
    valid = s.sensor_frame_valid
    assert valid.shape[1] == 3
    assert (~valid).mean() == pytest.approx(0.3, abs=0.03)
    lost = np.flatnonzero(~valid[1:, 0]) + 1  # IMU frames lost after the first tick
    np.testing.assert_array_equal(s.imu_gyro_rad_s[lost], s.imu_gyro_rad_s[lost - 1])
    left = np.flatnonzero(~valid[1:, 1]) + 1
    np.testing.assert_array_equal(s.ankle_force_n[left, 0], s.ankle_force_n[left - 1, 0])
    # delivered frames carry fresh readings (the gyro changes from tick to tick)
    kept = np.flatnonzero(valid[1:, 0]) + 1
    assert np.mean(np.any(s.imu_gyro_rad_s[kept] != s.imu_gyro_rad_s[kept - 1], axis=1)) > 0.99


def test_without_sensor_faults_every_frame_arrives(walks):
    off = walks["encoders_only"].sensors
    assert off.sensor_frame_valid.all()
    assert not np.array_equal(walks["faults"].sensors.imu_gyro_rad_s, off.imu_gyro_rad_s)
