"""Encoder quantisation (issue 17 item 3): link and motor encoders read whole counts."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rh2_sim.bus import BusTiming, CommandBuffer
from rh2_sim.errors import ConfigError, ParameterError
from rh2_sim.params import ActuatorParams, BusParams, EncoderParams, JointFixtureParams
from rh2_sim.params.encoder import quantise_rad
from rh2_sim.plant import build_fixture

DT = 1e-4


def _fixture(link: int = 0, motor: int = 0, **bus):
    enc = EncoderParams(link_counts_per_rev=link, motor_counts_per_rev=motor)
    return build_fixture(JointFixtureParams(actuator=ActuatorParams(encoder=enc)),
                         BusParams(**bus))


def _ramp_readings(plant, rate_rad_per_step: float, n_steps: int):
    """Move the link (and its rotor, spring relaxed) along θ_k = k · rate, read the encoder
    after each step; returns (θ at each step's start, readings)."""
    n = plant.gear_ratio.item()
    theta, readings = [], []
    for k in range(n_steps):
        th = k * rate_rad_per_step
        plant.data.qpos[plant.link_qpos] = th
        plant.data.qpos[plant.rotor_qpos] = n * th
        plant.data.qvel[:] = 0.0
        theta.append(th)
        plant.step(1)
        readings.append(plant.encoder().item())
    return np.array(theta), np.array(readings)


@pytest.mark.parametrize("counts", [4096, 2**17])
def test_a_slow_ramp_reads_as_a_staircase_of_two_pi_over_counts(counts):
    delta = 2 * math.pi / counts
    k_sc = 20  # T_sc = 2 ms: the reading at step k is the ramp 20 steps earlier
    plant = _fixture(link=counts, sensor_delay_s=k_sc * DT, actuator_delay_s=0.0)
    plant.reset(0.0)
    rate = delta / 37.3  # ≈ 37 steps per count
    theta, r = _ramp_readings(plant, rate, 40 * 37 + k_sc + 1)
    seen = theta[: len(theta) - k_sc]  # the angle each reading (from step k_sc on) saw
    r = r[k_sc - 1: len(r) - 1]
    levels = r / delta
    assert np.allclose(levels, np.round(levels), rtol=0, atol=1e-9)  # whole counts
    jumps = np.round(np.diff(levels)).astype(int)
    assert set(jumps) == {0, 1}  # a staircase of steps of exactly Δ
    assert np.allclose(np.diff(levels)[jumps == 1], 1.0, rtol=0, atol=1e-9)
    assert np.all(np.abs(r - seen) <= delta / 2 + 1e-15)
    # each count is held for Δ / rate = 37.3 steps (37 or 38), and the reading moves up a
    # count when the angle passes the count's upper midpoint (k + ½) Δ
    edges = np.flatnonzero(jumps) + 1
    assert set(np.diff(edges)) <= {37, 38}
    for e in edges:
        level = round(levels[e])
        assert seen[e - 1] < (level - 0.5) * delta <= seen[e]


def test_rounding_convention_nearest_count_ties_up():
    d = 2 * math.pi / 1000
    x = np.array([0.0, 0.49 * d, 0.5 * d, -0.5 * d, -0.51 * d, 2.5 * d, -2.5 * d])
    assert np.allclose(quantise_rad(x, d) / d, [0, 0, 1, 0, -1, 3, -2], atol=1e-12)
    # Δ = 0 (an ideal encoder) passes the angle through bit for bit, also per element
    y = np.array([0.1234567891, -2.0])
    assert np.array_equal(quantise_rad(y, 0.0), y)
    assert np.array_equal(quantise_rad(y, np.array([0.0, d])), [y[0], quantise_rad(-2.0, d)])


@pytest.mark.parametrize("jitter_steps", [0, 3])
def test_the_controller_receives_the_count_plus_noise(jitter_steps):
    """In the closed loop (bus delay, noise σ, with or without jitter) the controller's
    input is q(θ_l(t − T_sc − jitter)) + n: the stepper's reading minus the same noise
    draws is a whole number of counts, the reading itself is not."""
    from rh2_sim.bus import EncoderNoise
    from rh2_sim.params import BusFaults
    from rh2_sim.simulation import Sinusoid, run_closed_loop
    from tests.simulation.test_loop import _Reflect

    counts, sigma = 4096, 5e-5
    delta = 2 * math.pi / counts
    bus = BusParams(encoder_noise_rad=sigma,
                    faults=BusFaults(sensor_jitter_s=jitter_steps * DT))
    enc = EncoderParams(link_counts_per_rev=counts)
    plant = build_fixture(JointFixtureParams(actuator=ActuatorParams(encoder=enc)), bus,
                          n_sim=2)
    timing = BusTiming.build(bus, plant.shape, DT)
    rec, _ = run_closed_loop(plant, _Reflect(), Sinusoid(0.05, 2.0), timing,
                             EncoderNoise(sigma, np.random.default_rng(7)), 0.24,
                             fault_rng=np.random.default_rng(3))
    draws = EncoderNoise(sigma, np.random.default_rng(7))
    noise = np.array([draws(np.zeros((2, 1))) for _ in range(rec.time_s.size)])
    counts_read = (rec.encoder_rad - noise) / delta
    np.testing.assert_allclose(counts_read, np.round(counts_read), rtol=0, atol=1e-6)
    assert np.ptp(np.round(counts_read)) > 10  # it moved over many counts
    raw = rec.encoder_rad / delta  # the noise comes after the count: not whole counts
    assert np.mean(np.abs(raw - np.round(raw)) > 1e-3) > 0.9


def test_ideal_encoders_are_todays_model():
    """Counts 0: the same compiled model (MJCF) and bit-identical readings and motion."""
    a, b = _fixture(), build_fixture()
    assert a.model.nu == b.model.nu and np.array_equal(a.model.actuator_history,
                                                       b.model.actuator_history)
    for p in (a, b):
        p.reset(0.1)
        p.set_command(np.full((1, 1), 0.2), np.zeros((1, 1)), np.zeros((1, 1)))
        p.step(500)
    assert np.array_equal(a.data.qpos, b.data.qpos) and np.array_equal(a.encoder(), b.encoder())


def _command_step_run(plant, k_ca: int, n_steps: int, quantised: bool):
    """An acceleration (feedforward torque) step sent at step 24; the current [A] after
    every step."""
    timing = BusTiming.build(BusParams(sensor_delay_s=0.0, actuator_delay_s=k_ca * DT,
                                       cycle_s=24 * DT), plant.shape, DT)
    plant.reset(0.0)
    if quantised:
        plant.driver_commands = CommandBuffer(timing, plant.command_triplets())
    zero = np.zeros((1, 1))
    out = []
    for step in range(n_steps):
        if step == 24:
            plant.set_command(zero, zero, np.full((1, 1), 1e3))
        if quantised and step % 24 == 0:  # the bus sends a command every tick
            plant.driver_commands.push(step, plant.command_triplets())
        plant.step(1)
        out.append(plant.current_a().item())
    return np.array(out)


@pytest.mark.parametrize("k_ca", [0, 1, 40])
def test_motor_encoder_loop_keeps_the_command_delay(k_ca):
    """With a fine motor encoder (2^40 counts: Δ_m = 5.7e-12 rad) the plant feeds the
    driver itself at every step: the same motion as MuJoCo's delayed controls, to the
    quantisation (the T_ca delay is exact)."""
    ideal = _command_step_run(_fixture(sensor_delay_s=0.0, actuator_delay_s=k_ca * DT),
                              k_ca, 300, False)
    fine = _command_step_run(_fixture(motor=2**40, sensor_delay_s=0.0,
                                      actuator_delay_s=k_ca * DT), k_ca, 300, True)
    moved = np.flatnonzero(np.abs(ideal) > 0.1)[0]  # ≫ the holding current
    assert moved == 24 + k_ca  # sent before step 24, the command acts from step 24 + k
    assert np.flatnonzero(np.abs(fine) > 0.1)[0] == moved
    assert np.max(np.abs(fine - ideal)) < 1e-8 * np.max(np.abs(ideal))


def test_motor_encoder_error_is_r_minus_counts():
    """The driver's integrator accumulates r − q(θ_m) (explicit Euler: one step adds
    dt·(r − q(θ_m)) evaluated at the step's start)."""
    counts = 64
    delta = 2 * math.pi / counts
    plant = _fixture(motor=counts, sensor_delay_s=0.0, actuator_delay_s=0.0)
    timing = BusTiming.build(BusParams(sensor_delay_s=0.0, actuator_delay_s=0.0,
                                       cycle_s=24 * DT), plant.shape, DT)
    plant.reset(0.0)
    plant.driver_commands = CommandBuffer(timing, plant.command_triplets())
    theta_m = 0.3 * delta  # reads as 0 counts
    plant.data.qpos[plant.rotor_qpos] = theta_m
    r = 0.7 * delta
    plant.set_command(np.full((1, 1), r / plant.gear_ratio.item()), np.zeros((1, 1)),
                      np.zeros((1, 1)))
    plant.driver_commands.push(0, plant.command_triplets())
    before = plant.driver_integrator().item()
    plant.step(1)
    assert plant.driver_integrator().item() - before == pytest.approx(DT * (r - 0.0),
                                                                      rel=1e-9)
    # the controls last sent are what the plant holds afterwards (not the per-step ones)
    assert plant.command_triplets()[0].item() == pytest.approx(r)


@pytest.mark.parametrize("backlash_rad", [0.0, 3e-3])
def test_quantised_motor_encoder_with_load_friction_fused_loop_is_the_general_one(
        backlash_rad):
    """Every motor encoder quantised and μ > 0: the plant's fused per-step loop moves the
    joint bit for bit as the general loop (quantised controls, then the friction bound),
    with and without a load and backlash."""
    from dataclasses import replace

    base = ActuatorParams(encoder=EncoderParams(motor_counts_per_rev=200),
                          backlash_rad=backlash_rad)
    act = replace(base, friction=replace(base.friction, load_coefficient=0.3))
    bus = BusParams(sensor_delay_s=0.0, actuator_delay_s=3 * DT, cycle_s=24 * DT)
    runs = []
    for fused in (True, False):
        plant = build_fixture(JointFixtureParams(actuator=act), bus)
        assert plant._fused_friction  # the fixture takes the fused loop ...
        plant._fused_friction = fused  # ... unless told otherwise
        plant._kernel = None  # the Python loops (the compiled one: test_native_steps.py)
        timing = BusTiming.build(bus, plant.shape, DT)
        plant.reset(0.0)
        plant.driver_commands = CommandBuffer(timing, plant.command_triplets())
        bounds = []
        for tick in range(20):
            plant.set_command(np.full((1, 1), 0.02 * np.sin(0.5 * tick)), np.zeros((1, 1)),
                              np.zeros((1, 1)))
            plant.driver_commands.push(24 * tick, plant.command_triplets())
            if tick % 2:
                plant.step(24)
            else:
                plant.step_with_load(np.full((24, 1, 1), 8.0 + tick))
            bounds.append(plant.model.dof_frictionloss[plant.rotor_dof].item())
        runs.append((plant.data.qpos.copy(), plant.data.act.copy(), plant.data.ctrl.copy(),
                     np.array(bounds)))
    (q1, a1, c1, b1), (q2, a2, c2, b2) = runs
    assert np.ptp(b1) > 0.0  # the load-dependent bound moved
    assert np.array_equal(q1, q2) and np.array_equal(a1, a2) and np.array_equal(c1, c2)
    assert np.array_equal(b1, b2)


def test_a_quantised_motor_encoder_needs_the_command_buffer():
    plant = _fixture(motor=2000, sensor_delay_s=0.0, actuator_delay_s=0.0)
    plant.reset(0.0)
    with pytest.raises(ConfigError, match="command buffer"):
        plant.step(1)


@pytest.mark.parametrize("bad", [-1, 1.5, float("nan"), True, "2000"])
def test_bad_counts_are_refused(bad):
    with pytest.raises(ParameterError, match="encoder.link_counts_per_rev"):
        EncoderParams(link_counts_per_rev=bad)
    with pytest.raises(ParameterError, match="encoder.motor_counts_per_rev"):
        EncoderParams(motor_counts_per_rev=bad)


def test_counts_per_joint_from_the_actuator_file(tmp_path):
    from rh2_sim.robot.actuators import load_actuators
    from rh2_sim.robot.paths import ACTUATORS_PATH

    text = ACTUATORS_PATH.read_text()
    knee = text.replace("[joint.knee]\n", "[joint.knee]\nlink_encoder_counts_per_rev = 131072\n"
                                          "motor_encoder_counts_per_rev = 2000\n")
    (tmp_path / "a.toml").write_text(knee)
    acts = load_actuators(tmp_path / "a.toml")
    assert acts["left_knee"].params.encoder == EncoderParams(131072, 2000)
    assert acts["right_knee"].params.encoder == EncoderParams(131072, 2000)
    assert acts["left_hip_yaw"].params.encoder.ideal
    assert all(a.params.encoder.ideal for a in load_actuators().values())
    for bad in ("-5", "2000.5", "nan"):
        (tmp_path / "b.toml").write_text(
            text.replace("[joint.knee]\n", f"[joint.knee]\nlink_encoder_counts_per_rev = {bad}\n"))
        with pytest.raises(ParameterError, match="link_encoder_counts_per_rev"):
            load_actuators(tmp_path / "b.toml")


def test_joint_scenario_encoder_table(tmp_path):
    from rh2_sim.studies.scenario import load_scenario, scenario_to_toml

    assert load_scenario("feasible").encoder.ideal
    path = tmp_path / "s.toml"
    path.write_text("[encoder]\nlink_counts_per_rev = 524288\nmotor_counts_per_rev = 2000\n")
    s = load_scenario(path)
    assert s.encoder == EncoderParams(524288, 2000)
    path.write_text(scenario_to_toml(s))
    assert load_scenario(path) == s
    assert "[encoder]" not in scenario_to_toml(load_scenario("feasible"))
    path.write_text("[encoder]\nmotor_counts_per_rev = -1\n")
    with pytest.raises(ParameterError, match="encoder.motor_counts_per_rev = -1"):
        load_scenario(path)
