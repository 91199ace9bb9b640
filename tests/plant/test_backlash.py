"""Backlash (``ActuatorParams.backlash_rad``): the spring tendon's dead band ±b/2.

The spring torque is c·(δ − b/2) above the play, c·(δ + b/2) below, 0 inside
(δ = θ_m/N − θ_l). Checked: the force law at the joint, the free play of a held motor
(the link travels exactly b before the spring engages), no energy gain in an undriven
oscillation through the play, and b = 0 reproducing today's plant bit for bit.
"""

from __future__ import annotations

from dataclasses import replace

import mujoco
import numpy as np
import pytest

from rh2_sim.errors import ParameterError
from rh2_sim.params import (
    ActuatorParams,
    BusParams,
    FrictionParams,
    JointFixtureParams,
    MotorParams,
)
from rh2_sim.plant import build_fixture, simulate_open_loop

B_RAD = 0.01
NO_DELAY = BusParams(sensor_delay_s=0.0, actuator_delay_s=0.0)


def _fixture(actuator: ActuatorParams, **kw):
    plant = build_fixture(JointFixtureParams(actuator=actuator), NO_DELAY, **kw)
    plant.reset(0.0)
    return plant


def test_spring_torque_is_zero_inside_the_play_and_linear_beyond():
    a = ActuatorParams(backlash_rad=B_RAD)
    plant = _fixture(a, closed_loop=False)
    m, d, c = plant.model, plant.data, a.stiffness_nm_per_rad
    for theta_l in np.linspace(-3 * B_RAD, 3 * B_RAD, 61):
        d.qpos[plant.link_qpos] = theta_l
        mujoco.mj_forward(m, d)
        delta = -theta_l  # the rotor is at 0
        expected = c * np.sign(delta) * max(abs(delta) - B_RAD / 2, 0.0)
        assert d.qfrc_passive[plant.link_dof].item() == pytest.approx(expected, abs=1e-12)
        assert plant.spring_torque_nm().item() == pytest.approx(expected, abs=1e-12)
        assert plant.transmitted_torque_from_state_nm().item() == pytest.approx(expected,
                                                                                abs=1e-12)


@pytest.mark.parametrize("b_rad", [0.0, B_RAD, 0.05])
def test_held_motor_link_travels_the_play_before_engaging(b_rad):
    """Locked rotor, damped link: a load ±τ parks the link at ∓(b/2 + τ/c); the span between
    the two rest positions less the spring's 2τ/c is the free play."""
    a = ActuatorParams(backlash_rad=b_rad, motor=MotorParams(rotor_inertia_kg_m2=1e6),
                       friction=FrictionParams(viscous_nm_s_per_rad=0.0, coulomb_nm=0.0,
                                               coulomb_asymmetry_nm=0.0))  # motor held
    plant = _fixture(a, closed_loop=False)
    plant.model.dof_damping[plant.link_dof] = 5.0    # settles the link (no static effect)
    tau, rest = 0.5, []
    for sign in (1.0, -1.0):
        plant.set_load(np.full((1, 1), sign * tau))
        plant.step(round(3.0 / plant.model.opt.timestep))
        rest.append(plant.link_position().item() - plant.motor_position().item() / 100.0)
        assert plant.spring_torque_nm().item() == pytest.approx(sign * tau, rel=1e-6)
    play = rest[1] - rest[0] - 2 * tau / a.stiffness_nm_per_rad
    assert play == pytest.approx(b_rad, abs=1e-7)


def _undriven_energy(b_rad: float) -> np.ndarray:
    """Energy ½J_l ω_l² + ½J_m ω_m² + ½c·(δ beyond the play)² every physics step of 5 s of
    a frictionless joint (negligible electrical damping) whose link starts at 0.5 rad/s."""
    a = ActuatorParams(backlash_rad=b_rad, motor=MotorParams(resistance_ohm=1e6),
                       friction=FrictionParams(viscous_nm_s_per_rad=0.0, coulomb_nm=0.0,
                                               coulomb_asymmetry_nm=0.0))
    plant = _fixture(a, closed_loop=False)
    m, d = plant.model, plant.data
    d.qvel[plant.link_dof] = 0.5
    j_l, j_m = JointFixtureParams().link_inertia_kg_m2, a.motor.rotor_inertia_kg_m2
    energy, stretch = [], []
    for _ in range(round(5.0 / m.opt.timestep)):
        tau = plant.transmitted_torque_from_state_nm().item()
        energy.append(0.5 * j_l * d.qvel[plant.link_dof].item() ** 2
                      + 0.5 * j_m * d.qvel[plant.rotor_dof].item() ** 2
                      + 0.5 * tau ** 2 / a.stiffness_nm_per_rad)
        stretch.append(d.qpos[plant.rotor_qpos].item() / 100 - d.qpos[plant.link_qpos].item())
        plant.step(1)
    s = np.array(stretch)
    assert np.sum(np.diff(np.abs(s) < b_rad / 2) != 0) > 20  # it crosses the play often
    return np.array(energy)


def test_undriven_oscillation_through_the_play_gains_no_energy():
    e = _undriven_energy(B_RAD)
    n = len(e) // 5
    assert np.max(e) < e[0] * (1 + 2e-3)               # the integrator's bounded ripple
    assert np.mean(e[-n:]) <= np.mean(e[:n]) * (1 + 1e-4)  # no growth, first to last second


def test_zero_width_is_the_plant_without_backlash():
    u = 0.5 + 0.3 * np.sin(np.linspace(0.0, 6.0, 100))
    a = simulate_open_loop(u, 5.0, 1e-3)
    b = simulate_open_loop(u, 5.0, 1e-3, JointFixtureParams(
        actuator=replace(ActuatorParams(), backlash_rad=0.0)))
    assert np.array_equal(a.theta_l, b.theta_l) and np.array_equal(a.current, b.current)
    # and a backlash changes it
    c = simulate_open_loop(u, 5.0, 1e-3, JointFixtureParams(
        actuator=ActuatorParams(backlash_rad=B_RAD)))
    assert np.max(np.abs(c.theta_l - a.theta_l)) > B_RAD / 4


@pytest.mark.parametrize("b", [-1e-3, float("nan"), 0.2])
def test_bad_width_is_refused(b):
    with pytest.raises(ParameterError, match="backlash_rad"):
        ActuatorParams(backlash_rad=b)
