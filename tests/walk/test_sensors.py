"""The robot's IMU and ankle F/T through the bus: exact T_sc delay, noise from their own
generator, the measured CoP against MuJoCo's contact forces and the CoM, and nothing of
it changes the physics (tests/walk/test_sensors.py)."""

from __future__ import annotations

from types import SimpleNamespace

import mujoco
import numpy as np
import pytest

from rh2_sim.params import BusFaults, BusParams
from rh2_sim.params.sensors import SensorNoise
from rh2_sim.planning import Scenario
from rh2_sim.robot.mjcf import ROOT_JOINT_NAME
from rh2_sim.simulation.sensors import RobotSensors
from rh2_sim.walk import WalkConfig, run_walk
from rh2_sim.walk.legs import build_leg_plant
from rh2_sim.walk.zmp import measured_zmp_m

NOISE_FREE = SensorNoise(0.0, 0.0, 0.0, 0.0, 0.0)
STANDING_S = (0.7, 0.9)
"""Standing still: the settle's oscillation has decayed, the plan's pre-roll not ended."""
STOP_S = 1.6
"""The walks here end at this simulation time: standing, the weight shift, the lift-off
(1.3 s) and part of the single support — contacts made and broken, in a third less time."""


def dropped_robot(bus: BusParams):
    """The legs' model with its root 1 cm above its rest height (it falls onto the floor,
    no controller) and its noise-free sensors, both reset: (legs, sensors)."""
    legs = build_leg_plant(bus)
    qpos = legs.model.qpos0.copy()
    qpos[legs.model.joint(ROOT_JOINT_NAME).qposadr[0] + 2] += 0.01  # falls 1 cm
    legs.plant.reset(qpos=qpos)
    sensors = RobotSensors(legs.model, legs.plant.data, NOISE_FREE, np.random.default_rng(0))
    sensors.reset()
    return legs, sensors


def _readings(sensors: RobotSensors) -> np.ndarray:
    return _flat(sensors.read())


def _flat(s) -> np.ndarray:
    return np.concatenate([s.orientation_wxyz, s.gyro_rad_s, s.accelerometer_m_s2,
                           s.ankle_force_n.ravel(), s.ankle_torque_nm.ravel()])


@pytest.mark.parametrize("delay_steps", [2, 10, 17])
def test_a_delay_of_k_physics_steps_shifts_the_readings_by_exactly_k(delay_steps):
    """Two identical robots dropped onto the floor (no controller: the same physics), one
    with T_sc = k steps, one with T_sc = 1 step (the value one step old, no history): the
    delayed reading at step s is the undelayed one at step s − (k − 1), and before that the
    rest state's (the history filled at reset)."""
    dt = 0.0002
    runs = []
    for k in (delay_steps, 1):
        legs, sensors = dropped_robot(BusParams(sensor_delay_s=k * dt))
        values = [_readings(sensors)]
        for _ in range(400):  # 80 ms: the 1 cm fall (45 ms) and the landing
            legs.plant.step(1)
            values.append(_readings(sensors))
        runs.append(np.array(values))
    delayed, fresh = runs
    shift = delay_steps - 1
    np.testing.assert_array_equal(delayed[shift + 1:], fresh[1:len(fresh) - shift])
    np.testing.assert_array_equal(delayed[:shift + 1], np.repeat(fresh[1:2], shift + 1, 0))
    assert np.ptp(fresh[:, 9:], axis=0).max() > 10.0  # the feet hit the floor: it moved


class _ContactTruth:
    """Test-only: MuJoCo's true contact CoP per sole (sole frame), normal force and CoM."""

    def start(self, n, stepper):
        self.m, self.d = stepper.plant.model, stepper.plant.data
        self.cop = np.full((n, 2, 2), np.nan)
        self.fz = np.zeros((n, 2))
        self.com = np.zeros((n, 3))
        self.soles = [self.m.geom(f"{s}_sole").id for s in ("left", "right")]
        self.sites = [self.m.site(f"{s}_sole").id for s in ("left", "right")]

    def record(self, k, stepper):
        m, d, f6 = self.m, self.d, np.zeros(6)
        for j, g in enumerate(self.soles):
            moment, total = np.zeros(3), 0.0
            for i in range(d.ncon):
                c = d.contact[i]
                if g in (c.geom1, c.geom2):
                    mujoco.mj_contactForce(m, d, i, f6)
                    fz = abs((c.frame.reshape(3, 3).T @ f6[:3])[2])
                    moment, total = moment + fz * c.pos, total + fz
            self.fz[k, j] = total
            if total > 10.0:
                rot = d.site_xmat[self.sites[j]].reshape(3, 3)
                self.cop[k, j] = (rot.T @ (moment / total - d.site_xpos[self.sites[j]]))[:2]
        self.com[k] = d.subtree_com[1]


@pytest.fixture(scope="module")
def standing(default_plan):
    """The default walk noise-free with T_sc = 13 steps (a cycle + 1: the reading at tick
    k + 1 is the state MuJoCo's contact arrays describe at tick k), and with the default
    noise; their truth recorders."""
    out = {}
    for name, scenario in (
            ("aligned", Scenario(sensors=NOISE_FREE, bus=BusParams(sensor_delay_s=0.0026))),
            ("noisy", Scenario())):
        truth = _ContactTruth()
        out[name] = (run_walk(WalkConfig(scenario=scenario), default_plan(scenario),
                              recorders=(truth,), stop_s=STOP_S), truth)
    return out


def test_noise_free_cop_is_the_contact_forces_cop(standing):
    result, truth = standing["aligned"]
    t = result.time_s
    k = np.flatnonzero((t > 0.2) & (t < STANDING_S[1]))
    s = result.sensors
    np.testing.assert_allclose(s.foot_cop_m[k + 1], truth.cop[k], rtol=0, atol=2e-5)
    np.testing.assert_allclose(s.foot_normal_force_n[k + 1], truth.fz[k], rtol=0, atol=0.02)


def test_standing_still_the_measured_zmp_is_the_com_projection(standing):
    result, truth = standing["noisy"]
    t = result.time_s
    w = (t > STANDING_S[0]) & (t < STANDING_S[1])
    error = measured_zmp_m(result)[w] - truth.com[w, :2]
    assert np.abs(error.mean(axis=0)).max() < 2e-4
    assert np.sqrt(np.mean(error ** 2, axis=0)).max() < 1e-3


def test_noise_has_the_configured_size_and_leaves_the_physics_alone(standing, default_plan):
    noisy, aligned = standing["noisy"][0], standing["aligned"][0]
    scenario = Scenario(sensors=NOISE_FREE)
    default = run_walk(WalkConfig(scenario=scenario), default_plan(scenario), stop_s=STOP_S)
    np.testing.assert_array_equal(noisy.joints.link_rad, default.joints.link_rad)
    np.testing.assert_array_equal(noisy.bodies.com_m, default.bodies.com_m)
    e = noisy.sensors.imu_gyro_rad_s - default.sensors.imu_gyro_rad_s
    assert np.std(e) == pytest.approx(SensorNoise().gyro_noise_rad_s, rel=0.05)
    e = noisy.sensors.ankle_force_n - default.sensors.ankle_force_n
    assert np.std(e) == pytest.approx(SensorNoise().force_noise_n, rel=0.05)
    q = noisy.sensors.imu_orientation_wxyz
    np.testing.assert_allclose(np.linalg.norm(q, axis=1), 1.0, atol=1e-12)
    assert aligned.sensors.imu_orientation_wxyz.shape == q.shape


def test_noise_drawn_tick_by_tick_equals_noise_drawn_at_once():
    legs = build_leg_plant(BusParams())
    legs.plant.reset(qpos=legs.model.qpos0)
    raws, one_by_one = [], []
    a = RobotSensors(legs.model, legs.plant.data, SensorNoise(), np.random.default_rng(4))
    a.reset()
    for _ in range(5):
        legs.plant.step(12)
        raws.append(a.raw().copy())
        one_by_one.append(_readings(a))  # read(): raw + this tick's noise
    b = RobotSensors(legs.model, legs.plant.data, SensorNoise(), np.random.default_rng(4))
    at_once = [_flat(b.sample(row)) for row in b.with_noise(np.array(raws))]
    np.testing.assert_array_equal(at_once, one_by_one)


class _NoSensors:
    """Stands in for the sensor recorder: records nothing, touches nothing."""

    def __init__(self, noise, rng, *faults, live=False):
        self.noise = noise

    def start(self, n_tick, stepper):
        pass

    def record(self, k, stepper):
        pass

    def result(self):
        return None


def test_recording_the_sensors_does_not_change_the_physics(standing, monkeypatch,
                                                          default_plan):
    import rh2_sim.walk.run as run

    monkeypatch.setattr(run, "SensorRecorder", _NoSensors)
    bare = run.run_walk(WalkConfig(scenario=Scenario()), default_plan(Scenario()),
                        stop_s=STOP_S)
    recorded = standing["noisy"][0]
    for name in ("link_rad", "error_rad", "current_a", "spring_torque_nm"):
        np.testing.assert_array_equal(getattr(bare.joints, name),
                                      getattr(recorded.joints, name), err_msg=name)
    np.testing.assert_array_equal(bare.bodies.body_position_m, recorded.bodies.body_position_m)


def _dropped_robot(faults: BusFaults | None = None):
    """The walk's robot dropped 1 cm onto the floor (no controller), 2.4 ms ticks."""
    legs = build_leg_plant(BusParams(faults=faults or BusFaults()))
    qpos = legs.model.qpos0.copy()
    qpos[legs.model.joint(ROOT_JOINT_NAME).qposadr[0] + 2] += 0.01
    legs.plant.reset(qpos=qpos)
    return legs, SimpleNamespace(plant=legs.plant)


def test_per_tick_noise_is_the_batch_noise_bit_for_bit():
    """RobotSensors.with_noise_into (the stabilizer's per-tick reading, Python floats) gives
    exactly with_noise's numbers from the same draws, a zero rotation included."""
    legs, _ = _dropped_robot()
    rng = np.random.default_rng(9)
    a = RobotSensors(legs.model, legs.plant.data, SensorNoise(), np.random.default_rng(4))
    b = RobotSensors(legs.model, legs.plant.data, SensorNoise(), np.random.default_rng(4))
    raw = rng.standard_normal((3000, a.n_values)) * rng.choice([1e-3, 1.0, 300.0],
                                                               (3000, a.n_values))
    raw[:, :4] /= np.linalg.norm(raw[:, :4], axis=1, keepdims=True)
    expected = a.with_noise(raw)
    got = np.empty_like(raw)
    for row, out in zip(raw, got, strict=True):
        b.with_noise_into(row, out)
    np.testing.assert_array_equal(got, expected)
    still = RobotSensors(legs.model, legs.plant.data, SensorNoise(orientation_noise_rad=0.0),
                         np.random.default_rng(4))
    out = np.empty(a.n_values)
    still.with_noise_into(raw[0], out)  # |δ| = 0: the orientation unchanged
    np.testing.assert_array_equal(out[:4], raw[0, :4])
    quiet = RobotSensors(legs.model, legs.plant.data, NOISE_FREE, np.random.default_rng(4))
    quiet.with_noise_into(raw[1], out)
    np.testing.assert_array_equal(out, raw[1])


def test_per_tick_cop_is_foot_cop_bit_for_bit():
    """The per-tick CoP (Python floats) equals foot_cop's arrays, NaN where unloaded."""
    from rh2_sim.walk.sensors import FootGeometry, _TickCop, foot_cop

    legs, _ = _dropped_robot()
    feet = FootGeometry.of(legs.model)
    rng = np.random.default_rng(3)
    force = rng.normal(0.0, 1.0, (2000, 2, 3)) * [5.0, 5.0, 300.0]
    force[..., 2] -= 200.0  # mostly loaded (the floor pushes up: the leg pushes down)
    torque = rng.normal(0.0, 5.0, (2000, 2, 3))
    fz, cop = foot_cop(force, torque, feet)
    assert np.isnan(cop).any() and np.isfinite(cop).any()
    tick, tick_fz, tick_cop = _TickCop(feet), np.empty(2), np.empty((2, 2))
    for k in range(force.shape[0]):
        tick(np.concatenate([force[k], torque[k]], axis=1).ravel().tolist(), tick_fz,
             tick_cop)
        np.testing.assert_array_equal(tick_fz, fz[k])
        np.testing.assert_array_equal(tick_cop, cop[k])


@pytest.mark.parametrize("faults", [None, BusFaults(sensor_frame_loss=0.3,
                                                    sensor_jitter_s=0.0004)])
def test_a_live_sensor_channel_records_what_the_batch_one_does(faults):
    """SensorRecorder(live=True) — noise, held frames and CoP tick by tick, read by the
    stabilizer — records the same arrays, bit for bit, as the default (all at the end),
    and a second read at a tick returns the first (one reading per tick)."""
    from rh2_sim.walk.sensors import SensorRecorder

    legs, stepper = _dropped_robot(faults)
    recorders = [SensorRecorder(SensorNoise(), np.random.default_rng(5), faults,
                                np.random.default_rng(6), live=live) for live in (False, True)]
    n_tick = 60  # 144 ms: the fall, the landing, the bounce
    for r in recorders:
        r.start(n_tick, stepper)
    for k in range(n_tick):
        values, fz, cop = recorders[1].read(k, stepper)
        again = [v.copy() for v in recorders[1].read(k, stepper)]
        for r in recorders:
            r.record(k, stepper)
        for a, b in zip((values, fz, cop), again, strict=True):
            np.testing.assert_array_equal(a, b)
        legs.plant.step(12)
    batch, live = (r.result() for r in recorders)
    assert np.ptp(batch.foot_normal_force_n) > 10.0  # the feet hit the floor: it moved
    if faults is not None:
        assert not batch.sensor_frame_valid.all()
    for name, value in batch.arrays().items():
        np.testing.assert_array_equal(getattr(live, name), value, err_msg=name)
