"""The one-joint plant against closed-form solutions of Eqs. 1, 2, 6, 7."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from rh2_sim.params import ActuatorParams, FrictionParams, JointFixtureParams, MotorParams
from rh2_sim.plant import simulate_open_loop

NOMINAL = JointFixtureParams()
CURRENT_TOL_A = 1e-6
SPEED_REL_TOL = 2e-3
FREQ_REL_TOL = 2e-3
CREEP_TOL_RAD = 1e-3
"""Motor-side creep allowed in 1 s below breakaway (MuJoCo's frictionloss is soft)."""


def _fixture(motor=None, friction=None, stiffness=None, link_inertia=None) -> JointFixtureParams:
    act = NOMINAL.actuator
    act = replace(act, motor=motor or act.motor, friction=friction or act.friction,
                  stiffness_nm_per_rad=stiffness or act.stiffness_nm_per_rad)
    return JointFixtureParams(act, link_inertia or NOMINAL.link_inertia_kg_m2)


def _no_load_speed(p: ActuatorParams, u_m: float) -> float:
    """Steady motor speed: K_t i = f ω + C_t sign ω + ΔC_t and E u = R i + K_b ω."""
    m, fr = p.motor, p.friction
    f = fr.motor_viscous_nm_s_per_rad(p.gear.ratio, p.gear.torque_transfer)
    coulomb = math.copysign(fr.coulomb_nm, u_m) + fr.coulomb_asymmetry_nm
    drive = m.torque_constant_nm_per_a * m.supply_voltage_v * u_m / m.resistance_ohm
    return (drive - coulomb) / (f + m.torque_constant_nm_per_a * m.back_emf_v_s_per_rad
                                / m.resistance_ohm)


def test_locked_rotor_current_step():
    """With the rotor held (huge inertia), i(t) = V/R (1 − e^(−tR/L))."""
    params = _fixture(motor=replace(MotorParams(), rotor_inertia_kg_m2=1e6))
    u, dt = 0.5, 1e-4
    r = simulate_open_loop(np.full(40, u), 0.0, dt, params)
    m = params.actuator.motor
    v = m.supply_voltage_v * u
    expected = v / m.resistance_ohm * (1.0 - np.exp(-r.t * m.resistance_ohm / m.inductance_h))
    np.testing.assert_allclose(r.current, expected, atol=CURRENT_TOL_A)


@pytest.mark.parametrize("u_m", [0.3, -0.3])
def test_free_motor_reaches_no_load_speed(u_m):
    """Free joint: the motor settles where torque balances friction and back-EMF."""
    r = simulate_open_loop(np.full(600, u_m), 0.0, 2.5e-3)
    expected = _no_load_speed(NOMINAL.actuator, u_m)
    assert r.omega_m[-1] == pytest.approx(expected, rel=SPEED_REL_TOL)
    assert r.omega_l[-1] == pytest.approx(expected / NOMINAL.actuator.gear.ratio,
                                          rel=SPEED_REL_TOL)


def test_coulomb_asymmetry_makes_speeds_differ():
    """ΔC_t < 0 helps forwards and hinders backwards (Eq. 6)."""
    fwd = simulate_open_loop(np.full(600, 0.3), 0.0, 2.5e-3).omega_m[-1]
    bwd = simulate_open_loop(np.full(600, -0.3), 0.0, 2.5e-3).omega_m[-1]
    p = NOMINAL.actuator
    predicted_gap = fwd + bwd  # = −2ΔC_t / (f + K_t K_b / R)
    f = p.friction.motor_viscous_nm_s_per_rad(p.gear.ratio, 1.0) + (
        p.motor.torque_constant_nm_per_a * p.motor.back_emf_v_s_per_rad / p.motor.resistance_ohm)
    assert predicted_gap == pytest.approx(-2.0 * p.friction.coulomb_asymmetry_nm / f,
                                          rel=2e-2)
    assert fwd > -bwd > 0


def test_two_mass_oscillation_frequency():
    """Open circuit, no friction: rotor–spring–link rings at √(c (1/J_l + 1/(J_m N²)))."""
    params = _fixture(
        motor=replace(MotorParams(), resistance_ohm=1e9),
        friction=FrictionParams(viscous_nm_s_per_rad=0.0, coulomb_nm=0.0,
                                coulomb_asymmetry_nm=0.0),
    )
    dt = 2e-4
    n = 5000
    load = np.zeros(n)
    load[:5] = 1.0  # a short torque pulse on the link
    r = simulate_open_loop(np.zeros(n), load, dt, params)
    a = params.actuator
    j_rot = a.reflected_rotor_inertia_kg_m2
    omega = math.sqrt(a.stiffness_nm_per_rad * (1 / params.link_inertia_kg_m2 + 1 / j_rot))
    deflection = r.spring_torque_nm[10:]
    crossings = np.flatnonzero(np.diff(np.sign(deflection)) != 0)
    # linear interpolation of the crossing instants, then the mean period
    t = r.t[10:]
    tc = t[crossings] - deflection[crossings] * dt / (deflection[crossings + 1]
                                                      - deflection[crossings])
    period = 2.0 * np.mean(np.diff(tc))
    assert 2 * math.pi / period == pytest.approx(omega, rel=FREQ_REL_TOL)


def test_coulomb_friction_holds_below_breakaway():
    """A motor torque below C_t − |ΔC_t| leaves the joint (almost) still: bounded creep."""
    p = NOMINAL.actuator
    m, fr = p.motor, p.friction
    torque = 0.8 * (fr.coulomb_nm - abs(fr.coulomb_asymmetry_nm))
    u = torque * m.resistance_ohm / (m.torque_constant_nm_per_a * m.supply_voltage_v)
    for sign in (1.0, -1.0):
        r = simulate_open_loop(np.full(400, sign * u), 0.0, 2.5e-3)
        assert np.max(np.abs(r.theta_m)) < CREEP_TOL_RAD
    # and the same torque above breakaway moves it by far more
    r = simulate_open_loop(np.full(400, 1.5 * u / 0.8), 0.0, 2.5e-3)
    assert np.max(np.abs(r.theta_m)) > 100 * CREEP_TOL_RAD


def test_pgs_solves_the_fixture_friction_exactly_like_newton():
    """One friction row per fixture, on its own hinge: the fixture's PGS solver (chosen for
    speed) must give Newton's trajectory through stick and slip, to round-off."""
    from dataclasses import replace as _r

    import mujoco

    from rh2_sim.params import BusParams
    from rh2_sim.plant import build_fixture

    coulomb = NOMINAL.actuator.friction.coulomb_nm
    rows = [_fixture(friction=_r(NOMINAL.actuator.friction, coulomb_nm=coulomb * s))
            for s in (0.5, 1.0, 3.0)]
    bus = BusParams(sensor_delay_s=0.0, actuator_delay_s=0.0)
    t = np.arange(400) * 2.5e-3
    u = 0.15 * np.sin(2 * math.pi * 2.0 * t)  # below breakaway near the zero crossings
    runs = []
    for solver in (None, mujoco.mjtSolver.mjSOL_NEWTON):
        plant = build_fixture(rows, bus, closed_loop=False)
        assert plant.model.opt.solver == mujoco.mjtSolver.mjSOL_PGS
        if solver is not None:
            plant.model.opt.solver = solver
        plant.reset(0.0)
        states = []
        for uk in u:
            plant.set_voltage_modulation(np.full((3, 1), uk))
            plant.step(25)
            states.append(np.concatenate([plant.data.qpos, plant.data.qvel, plant.data.act]))
        runs.append(np.array(states))
    pgs, newton = runs
    assert np.ptp(newton[:, :2]) > 1.0  # it moved (motor side), through stick and slip
    np.testing.assert_allclose(pgs, newton, rtol=0, atol=1e-12 * np.abs(newton).max())
