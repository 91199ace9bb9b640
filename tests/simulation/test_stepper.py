"""The loop split: the stepper's tick contract, the bus's command buffer, the recorders."""

from __future__ import annotations

import numpy as np
import pytest

from rh2_sim.bus import BusTiming, CommandBuffer, EncoderNoise
from rh2_sim.params import BusFaults, BusParams, JointFixtureParams
from rh2_sim.plant import build_fixture
from rh2_sim.simulation import (
    ClosedLoopStepper,
    JointRecorder,
    Sinusoid,
    VoltageDemandRecorder,
    run_closed_loop,
)
from tests.simulation.test_loop import _Reflect

DT = 1e-4


def _in_effect_by_definition(sent, step, delay, first):
    """The last command sent at a step <= step - delay, else the reset command."""
    known = [c for s, c in sent if s <= step - delay]
    return known[-1] if known else first


@pytest.mark.parametrize("delays", [[[0, 0]], [[7, 7]], [[24, 24]], [[0, 13], [30, 5]]])
def test_command_buffer_gives_the_last_command_sent_at_least_t_ca_earlier(delays):
    delays = np.array(delays)
    shape, cyc = delays.shape, 12
    timing = BusTiming(DT, cyc, np.zeros(shape, dtype=int), delays, (BusFaults(),) * shape[0])
    rng = np.random.default_rng(1)
    first = rng.normal(size=(3, *shape))
    buf = CommandBuffer(timing, first)
    sent = []
    for k in range(12):
        step = k * cyc
        command = rng.normal(size=(3, *shape))
        buf.push(step, command)
        sent.append((step, command))
        for s in range(step, step + cyc):  # every physics step of the tick
            got = buf.in_effect(s)
            for i, j in np.ndindex(shape):
                want = _in_effect_by_definition(sent, s, delays[i, j], first)
                assert np.array_equal(got[:, i, j], want[:, i, j]), (k, s, i, j)


def _stepper(faults=None, n_sim=3, actuator_delays_s=(0.004, 0.0006, 0.0048)):
    faults = BusFaults() if faults is None else faults
    buses = [BusParams(actuator_delay_s=d, faults=faults) for d in actuator_delays_s[:n_sim]]
    plant = build_fixture([JointFixtureParams()] * n_sim, buses)
    timing = BusTiming.build(buses, plant.shape, DT)
    reference = Sinusoid(np.array([[0.3], [0.2], [0.1]])[:n_sim], 4.0)  # saturates
    return ClosedLoopStepper(plant, _Reflect(), reference, timing,
                             EncoderNoise(5e-5, np.random.default_rng(0)),
                             raise_on_divergence=False, fault_rng=np.random.default_rng(2))


class _Clock:
    """Records the plant's clock and the stepper's tick time at each record."""

    def start(self, n_tick, stepper):
        self.seen = np.full((n_tick, 2), np.nan)

    def record(self, k, stepper):
        self.seen[k] = stepper.plant.time_s, stepper.t_s

    def result(self):
        return self.seen


def test_recorders_see_the_tick_state_before_the_physics_advances():
    stepper = _stepper()
    stepper.reset()
    clock = _Clock()
    n = 40
    clock.start(n, stepper)
    for k in range(n):
        stepper.send(k)
        clock.record(k, stepper)
        stepper.advance()
        assert stepper.plant.time_s == pytest.approx((k + 1) * stepper.cycle_s, abs=1e-12)
    want = np.arange(n) * stepper.cycle_s
    np.testing.assert_allclose(clock.result()[:, 0], want, rtol=0, atol=1e-12)
    np.testing.assert_allclose(clock.result()[:, 1], want, rtol=0, atol=1e-12)


def test_stepping_by_hand_gives_run_closed_loops_recording():
    n = 60
    stepper = _stepper()
    stepper.reset()
    joints = JointRecorder()
    joints.start(n, stepper)
    for k in range(n):
        stepper.send(k)
        joints.record(k, stepper)
        stepper.advance()
    by_hand = joints.result()
    s = _stepper()
    rec, diverged = run_closed_loop(s.plant, s.controller, s.reference, s.timing, s.noise,
                                    n * s.cycle_s, raise_on_divergence=False,
                                    fault_rng=np.random.default_rng(2))
    for name in ("link_rad", "encoder_rad", "setpoint_rad", "voltage_modulation", "current_a"):
        assert np.array_equal(getattr(by_hand, name), getattr(rec, name)), name
    assert not diverged.any()


@pytest.mark.parametrize("faults", [BusFaults(), BusFaults(command_frame_loss=0.3,
                                                           sensor_frame_loss=0.2)])
def test_voltage_demand_channel_agrees_with_the_recorded_driver_output(faults):
    # per-drive T_ca and lost commands: the demand is the law for the command in effect
    s = _stepper(faults)
    demand = VoltageDemandRecorder()
    rec, _ = run_closed_loop(s.plant, s.controller, s.reference, s.timing, s.noise, 0.3,
                             recorders=(demand,), raise_on_divergence=False,
                             fault_rng=np.random.default_rng(2))
    d = demand.result()
    sat = rec.saturated
    assert sat.any() and (~sat).any()
    assert faults == BusFaults() or not rec.command_delivered.all()
    assert np.array_equal(np.abs(d) >= 1.0, sat)
    # u_m = V'/(s E) and d = V'/V_max: unclamped, d V_max = u_m s E
    p = s.plant
    free = ~sat
    np.testing.assert_allclose((d * p.voltage_limit)[free],
                               (rec.voltage_modulation * p.supply_scaled)[free],
                               rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(np.abs(rec.voltage_modulation[sat] * p.supply_scaled
                                      / np.broadcast_to(p.voltage_limit, d.shape)[sat]),
                               1.0, rtol=1e-12)


class _LawOnTheCommandSentEarlier:
    """The driver law, written out, on the command sent ⌈T_ca / cycle⌉ ticks earlier (the
    reset command before the first arrives)."""

    def start(self, n_tick, stepper):
        self.lag = -(-stepper.timing.actuator_delay_steps // stepper.cycle_steps)
        self.sent = []
        self.first = stepper.plant.command_triplets().copy()
        self.worst = 0.0

    def record(self, k, stepper):
        p = stepper.plant
        self.sent.append(p.command_triplets().copy())
        src = k - self.lag
        ctrl = np.empty((3, *p.shape))
        for i, j in np.ndindex(p.shape):
            ctrl[:, i, j] = (self.sent[src[i, j]] if src[i, j] >= 0 else self.first)[:, i, j]
        th, w = p.motor_position(), p.motor_velocity()
        tau = (p.kp * (ctrl[0] - th) + p.kd * (ctrl[1] - w) + p.ki * p.driver_integrator()
               + ctrl[2])
        want = p.resistance / p.motor_constant * tau + p.motor_constant * w
        self.worst = max(self.worst, float(np.max(np.abs(stepper.voltage_demand - want)
                                                  / (1.0 + np.abs(want)))))

    def result(self):
        return self.worst


def test_the_driver_law_acts_on_the_command_in_effect_not_the_last_sent():
    s = _stepper(BusFaults(command_frame_loss=0.3))
    law = _LawOnTheCommandSentEarlier()
    run_closed_loop(s.plant, s.controller, s.reference, s.timing, s.noise, 0.2,
                    recorders=(law,), raise_on_divergence=False,
                    fault_rng=np.random.default_rng(2))
    assert law.result() < 1e-12


class _ArrayInstantsOnly:
    """The same reference without ``scalar_instant``: asked at arrays of instants."""

    def __init__(self, base):
        self.base = base

    def __call__(self, t_s):
        assert not isinstance(t_s, float)
        return self.base(t_s)


def _smooth_plan_reference():
    from rh2_sim.walk import PlanReference

    t = np.arange(0.0, 0.3, 0.01)
    w = 2 * np.pi * 3.0
    q = 0.05 * np.sin(w * t)[:, None] * (1 - np.cos(2 * np.pi * t / 0.3))[:, None]
    qd = np.gradient(q, t, axis=0)
    return PlanReference(t, q, qd, np.gradient(qd, t, axis=0), time_offset_s=0.02)


def test_plan_reference_at_a_float_instant_is_the_array_of_that_instant():
    ref = _smooth_plan_reference()
    for t in (-0.01, 0.0, 0.0213, 0.15, 0.3199, 0.33, 0.5):  # before, inside, after the plan
        a, b = ref(t), ref(np.full((1, 1), t))
        for name in ("position_rad", "velocity_rad_s", "acceleration_rad_s2"):
            assert getattr(a, name).shape == (1, 1)
            assert np.array_equal(getattr(a, name), getattr(b, name)), (t, name)


def test_float_instants_give_the_closed_loop_of_arrays_of_instants_bit_for_bit():
    """One row with common bus delays: the stepper asks a ``scalar_instant`` reference at
    floats t ∓ T (no array formed); the i-PID around it records the same bits as when the
    reference is asked at arrays of instants."""
    from rh2_sim.control import make_controller
    from rh2_sim.control.around_reference import AroundReference
    from rh2_sim.simulation.stepper import _scalar_instants

    bus = BusParams()
    recs = []
    for wrap in (False, True):
        plant = build_fixture(JointFixtureParams(), bus, n_sim=1)
        timing = BusTiming.build(bus, plant.shape, DT)
        reference = _smooth_plan_reference()
        assert _scalar_instants(reference, plant.shape, timing.sensor_delay_s,
                                timing.actuator_delay_s)
        controller = AroundReference(make_controller("ipid", {"setpoint_rate": "reference"}))
        rec, _ = run_closed_loop(plant, controller,
                                 _ArrayInstantsOnly(reference) if wrap else reference,
                                 timing, EncoderNoise(5e-5, np.random.default_rng(0)), 0.35)
        recs.append(rec)
    for name in ("link_rad", "encoder_rad", "setpoint_rad", "voltage_modulation",
                 "current_a", "spring_torque_nm", "reference_rad"):
        assert np.array_equal(getattr(recs[0], name), getattr(recs[1], name)), name
    assert np.ptp(recs[0].setpoint_rad) > 0.01  # the reference moved the joint


def test_scalar_instants_only_for_one_row_with_common_delays():
    from rh2_sim.simulation.stepper import _scalar_instants

    ref, same = _smooth_plan_reference(), np.full((1, 3), 0.002)
    assert _scalar_instants(ref, (1, 3), same, same)
    assert not _scalar_instants(ref, (2, 3), np.full((2, 3), 0.002), np.full((2, 3), 0.002))
    assert not _scalar_instants(ref, (1, 3), np.array([[0.002, 0.002, 0.0024]]), same)
    assert not _scalar_instants(_ArrayInstantsOnly(ref), (1, 3), same, same)


class _LawPerTick:
    """The stepper's u_m and clamp flag read at every tick (the law evaluated there)."""

    def start(self, n_tick, stepper):
        self.u_m = np.full((n_tick, *stepper.shape), np.nan)
        self.saturated = np.zeros((n_tick, *stepper.shape), dtype=bool)

    def record(self, k, stepper):
        self.u_m[k] = stepper.voltage_modulation
        self.saturated[k] = stepper.saturated

    def result(self):
        return self.u_m, self.saturated


@pytest.mark.parametrize("block_ticks", [1, 7, 256])
def test_joint_recorders_blockwise_driver_law_is_the_law_at_every_tick(block_ticks,
                                                                       monkeypatch):
    # lost commands and per-drive T_ca: the command in effect changes irregularly
    monkeypatch.setattr(JointRecorder, "law_block_ticks", block_ticks)
    s = _stepper(BusFaults(command_frame_loss=0.3))
    per_tick = _LawPerTick()
    rec, _ = run_closed_loop(s.plant, s.controller, s.reference, s.timing, s.noise, 0.2,
                             recorders=(per_tick,), raise_on_divergence=False,
                             fault_rng=np.random.default_rng(2))
    u_m, saturated = per_tick.result()
    assert rec.time_s.size % 7 and rec.time_s.size > 7  # a last, partial block
    assert np.array_equal(rec.voltage_modulation, u_m)
    assert np.array_equal(rec.saturated, saturated) and saturated.any()


def test_the_drivers_law_is_read_between_send_and_advance_only():
    s = _stepper()
    s.reset()
    with pytest.raises(RuntimeError, match="between"):
        s.voltage_demand  # noqa: B018 (before the first send)
    s.send(0)
    s.advance()
    with pytest.raises(RuntimeError, match="between"):
        s.voltage_modulation  # noqa: B018 (the state moved on: no stale law)
    s.send(1)
    before = s.voltage_demand.copy()
    s.advance()
    assert np.array_equal(s.voltage_demand, before)  # read in the tick: that tick's law
