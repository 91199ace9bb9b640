"""The stabilizer in the loop on a short recorded run: its estimate against MuJoCo's true
state (allowed here, in a test, only), the hook's neutrality, the corrected reference."""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
import pytest

from rh2_sim.planning import load_scenario, plan_gait
from rh2_sim.walk import WalkConfig, run_walk
from rh2_sim.walk.metrics import stabilizer_summary

RUN_S = 0.5
"""Plan time simulated after the settle [s] (the first weight shift)."""


@dataclass(frozen=True)
class ShortWalk(WalkConfig):
    """A walk cut after :data:`RUN_S` of its plan."""

    def duration_for_s(self, plan_duration_s: float) -> float:
        return self.settle_s + RUN_S


@pytest.fixture(scope="module")
def step():
    scenario = load_scenario("gaits/acyclic_step.toml")
    return scenario, plan_gait(scenario)


@pytest.fixture(scope="module")
def stabilized(step):
    scenario, plan = step
    return run_walk(ShortWalk(scenario=scenario, stabilizer=True), plan)


def test_estimated_com_error_matches_mujocos_true_state(stabilized):
    """ê_c (encoders + IMU, filtered) vs the true CoM − sole error (MuJoCo's subtree CoM
    and sole sites, weighted by the true normal forces, the same filter and delay)."""
    r = stabilized
    st = r.stabilizer
    lin_stab = r.config.scenario.stabilizer
    from rh2_sim.balance.linearisation import linearise_plan

    lin = linearise_plan(r.plan, r.config.robot, ("left_sole", "right_sole"),
                         r.legs.joint_names)
    b = r.bodies
    fz = np.stack([b.left_normal_force_n, b.right_normal_force_n], -1)
    w = fz / fz.sum(-1, keepdims=True)
    rel = b.com_m[:, None, :2] - np.stack([b.left_sole_m, b.right_sole_m], 1)[..., :2]
    t = r.time_s
    dt = r.config.scenario.timing.control_dt_s
    delay = r.config.scenario.bus.sensor_delay_s
    sample = np.clip(np.round((t - delay - r.config.settle_s) / dt).astype(int), 0,
                     lin.n_samples - 1)
    true = np.einsum("nf,nfi->ni", w, rel - lin.planned_com_from_sole_m[sample][..., :2])
    alpha = 1.0 - np.exp(-2 * np.pi * lin_stab.velocity_cutoff_hz * dt)
    start = r.config.settle_ticks
    filt = np.empty_like(true)
    filt[start] = true[start]
    for k in range(start + 1, t.size):
        filt[k] = filt[k - 1] + alpha * (true[k] - filt[k - 1])
    est = st.com_error_m
    diff = np.abs(est[start + 20:] - filt[start + 20 - 1:-1])  # T_sc: one tick older
    assert diff.max() < 1.5e-3, diff.max()
    assert np.abs(filt[start:]).max() > 1e-3  # the robot moved: the test can fail


def test_corrections_are_in_the_reference_the_errors_are_measured_against(stabilized, step):
    r = stabilized
    off = run_walk(ShortWalk(scenario=step[0], stabilizer=False), step[1])
    plan_ref = off.joints.reference_rad
    np.testing.assert_allclose(r.joints.reference_rad[:, 0] - plan_ref[:, 0],
                               r.stabilizer.joint_offset_rad, atol=1e-12)
    assert np.abs(r.stabilizer.joint_offset_rad).max() > 0
    np.testing.assert_array_equal(r.stabilizer.joint_offset_rad[:r.config.settle_ticks], 0.0)
    s = stabilizer_summary(r)
    assert s["enabled"] and s["corrections"]["com_offset_m"]["max"] > 0
    assert stabilizer_summary(off) == {"enabled": False, "gains": s["gains"]}


def test_stabilizer_off_is_the_replay_bit_for_bit(step):
    """--stabilizer off on a walk and the default on the [step] run the same loop (no
    hook, the plan's reference): identical arrays."""
    scenario, plan = step
    a = run_walk(ShortWalk(scenario=scenario), plan)  # [step]: off by default
    b = run_walk(ShortWalk(scenario=scenario, stabilizer=False), plan)
    assert a.stabilizer is None and b.stabilizer is None
    for name in ("link_rad", "setpoint_rad", "reference_rad", "current_a"):
        np.testing.assert_array_equal(getattr(a.joints, name), getattr(b.joints, name))


def test_default_is_on_for_walks_off_for_the_step():
    assert not WalkConfig(scenario=load_scenario("gaits/acyclic_step.toml")).stabilizer_enabled
    walk = load_scenario("gaits/walk_forward.toml")
    assert WalkConfig(scenario=walk).stabilizer_enabled
    assert not WalkConfig(scenario=walk, stabilizer=False).stabilizer_enabled


def test_the_recorded_sensors_are_what_the_stabilizer_read(stabilized):
    """The offline estimate from joints.npz/sensors.npz equals the online one: the sensor
    channel's noise stream is the stabilizer's."""
    from rh2_sim.balance.offline import estimated_errors

    com, dcm = estimated_errors(stabilized)
    np.testing.assert_allclose(com, stabilized.stabilizer.com_error_m, rtol=0, atol=1e-12)
    np.testing.assert_allclose(dcm, stabilized.stabilizer.dcm_error_m, rtol=0, atol=1e-12)


def test_the_stabilizer_reads_the_recorded_frames_under_bus_faults(step):
    """With frame loss and jitter on the sensor frames the stabilizer draws the same faults
    as the recording: the offline estimate from sensors.npz (lost frames held) equals the
    online one, and frames were lost."""
    from rh2_sim.balance.offline import estimated_errors
    from rh2_sim.planning.scenario import FaultsSpec

    scenario, plan = step
    faulty = replace(scenario, faults=FaultsSpec(sensor_frame_loss=0.3, sensor_jitter_s=0.0004))
    run = run_walk(ShortWalk(scenario=faulty, stabilizer=True), plan)
    assert not run.sensors.sensor_frame_valid.all()
    com, dcm = estimated_errors(run)
    np.testing.assert_allclose(com, run.stabilizer.com_error_m, rtol=0, atol=1e-12)
    np.testing.assert_allclose(dcm, run.stabilizer.dcm_error_m, rtol=0, atol=1e-12)


@pytest.fixture
def python_update(monkeypatch):
    """The stabilizer's Python update (``RH2_SIM_NATIVE=0``: the compiled one,
    balance/native_update.py, calls none of the Python functions counted below)."""
    from rh2_sim.balance import native_update

    monkeypatch.setenv("RH2_SIM_NATIVE", "0")
    native_update._load.cache_clear()
    yield
    native_update._load.cache_clear()


def test_the_sensors_are_read_once_per_tick_for_the_stabilizer_and_the_recording(
        step, monkeypatch, python_update):
    """One gather of the delayed sensor values and one noise draw per tick, shared by the
    stabilizer and sensors.npz (before: each read and drew its own), so the offline
    estimate from the recording is the online one bit for bit."""
    from rh2_sim.balance.offline import estimated_errors
    from rh2_sim.simulation.sensors import RobotSensors

    calls = {"raw": 0, "noise": 0}
    raw, noise = RobotSensors.raw, RobotSensors.with_noise_into

    def counted_raw(self, *a, **kw):
        calls["raw"] += 1
        return raw(self, *a, **kw)

    def counted_noise(self, *a, **kw):
        calls["noise"] += 1
        return noise(self, *a, **kw)

    monkeypatch.setattr(RobotSensors, "raw", counted_raw)
    monkeypatch.setattr(RobotSensors, "with_noise_into", counted_noise)
    scenario, plan = step
    run = run_walk(ShortWalk(scenario=scenario, stabilizer=True), plan)
    n_tick = run.time_s.size
    assert calls == {"raw": n_tick, "noise": n_tick}
    com, dcm = estimated_errors(run)
    np.testing.assert_array_equal(com, run.stabilizer.com_error_m)
    np.testing.assert_array_equal(dcm, run.stabilizer.dcm_error_m)


def test_the_compiled_update_estimates_from_what_sensors_npz_records(stabilized):
    """The compiled update (the default where a C compiler is found) reads the sensors
    once per tick too: the offline estimate from sensors.npz (Python) is its online one."""
    from rh2_sim.balance import native_update
    from rh2_sim.balance.offline import estimated_errors

    assert native_update.kernel() is not None
    com, dcm = estimated_errors(stabilized)
    np.testing.assert_array_equal(com, stabilized.stabilizer.com_error_m)
    np.testing.assert_array_equal(dcm, stabilized.stabilizer.dcm_error_m)


def _force_split_error_n(r, lin) -> np.ndarray:
    """Per tick of the plan's double supports: (F_L − F_R) − (2α − 1)(F_L + F_R) [N], the
    measured ankle F/T normal forces against the split the desired ZMP asks for."""
    t = r.time_s
    dt = r.config.scenario.timing.control_dt_s
    s = np.clip(np.round((t - r.config.scenario.bus.sensor_delay_s - r.config.settle_s) / dt)
                .astype(int), 0, lin.n_samples - 1)
    fz = np.nan_to_num(r.sensors.foot_normal_force_n)
    left, right = lin.sole_xy_m[s, 0], lin.sole_xy_m[s, 1]
    d = left - right
    desired = lin.zmp_m[s] + r.stabilizer.zmp_shift_m
    alpha = np.clip(np.einsum("ni,ni->n", desired - right, d) / np.einsum("ni,ni->n", d, d),
                    0, 1)
    error = (fz[:, 0] - fz[:, 1]) - (2 * alpha - 1) * fz.sum(-1)
    return error[(t >= r.config.settle_s) & lin.both_feet_planned[s]]


def test_foot_force_difference_control_brings_the_force_split_to_the_desired_one(
        stabilized, step):
    """The weight shift (double support) with K_f = 1e-4 m/(N·s) against K_f = 0: the
    measured F/T force difference follows the desired ZMP's split more closely; the
    correction reaches the reference the errors are measured against."""
    from rh2_sim.balance.linearisation import linearise_plan

    scenario, plan = step
    on = replace(scenario, stabilizer=replace(scenario.stabilizer,
                                              foot_force_gain_m_per_n_s=1e-4))
    r = run_walk(ShortWalk(scenario=on, stabilizer=True), plan)
    lin = linearise_plan(plan, r.config.robot, ("left_sole", "right_sole"), r.legs.joint_names)
    with_ffd = np.sqrt(np.mean(_force_split_error_n(r, lin) ** 2))
    without = np.sqrt(np.mean(_force_split_error_n(stabilized, lin) ** 2))
    assert with_ffd < 0.7 * without
    off = run_walk(ShortWalk(scenario=scenario, stabilizer=False), plan)
    np.testing.assert_allclose(r.joints.reference_rad[:, 0] - off.joints.reference_rad[:, 0],
                               r.stabilizer.joint_offset_rad, atol=1e-12)
