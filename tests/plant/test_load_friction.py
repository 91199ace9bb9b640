"""Load-dependent Harmonic Drive friction: Eq. 3's μ |τ_l| (``FrictionParams.load_coefficient``).

The rotor's Coulomb bound is C_t + μ |τ_fl| / (α_m N), τ_fl the spring torque, set by the
plant before every physics step. Checked against an independent scipy integration of the
one-joint plant with an exact stick/slip event model (written from the equations, not from
the plant code), a stick test below the load-dependent breakaway, and μ = 0 reproducing
the plant without the term bit for bit.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from rh2_sim.params import BusParams, FrictionParams, JointFixtureParams
from rh2_sim.plant import build_fixture, simulate_open_loop

DT_S = 1e-3
DURATION_S = 0.3
MU = 0.3
"""Large on purpose: the load term reaches ≈ 3 C_t, so leaving it out is far outside the
tolerances below."""
LINK_TOL_RAD = 2e-3
MOTOR_TOL_RAD = 0.05
CREEP_TOL_RAD = 1e-3
"""Motor-side creep allowed in 1 s below breakaway (MuJoCo's frictionloss is soft)."""


def _params(mu: float) -> JointFixtureParams:
    base = JointFixtureParams()
    return replace(base, actuator=replace(
        base.actuator, friction=replace(base.actuator.friction, load_coefficient=mu)))


def _inputs() -> tuple[np.ndarray, np.ndarray]:
    t = np.arange(0.0, DURATION_S, DT_S)
    u = 0.12 * np.sin(2 * np.pi * 4.0 * t)  # reversals: the rotor sticks and breaks away
    load = 15.0 + 5.0 * np.sin(2 * np.pi * 3.0 * t)  # a large transmitted torque
    return u, load


def _reference(params: JointFixtureParams, u: np.ndarray, load: np.ndarray) -> np.ndarray:
    """States (i, θ_m, ω_m, θ_l, ω_l) at the input instants, from Eqs. 1, 2, 3/6, 7 with an
    exact Coulomb law: sliding friction (C_t + μ|τ_fl|/N) sign ω_m + ΔC_t; sticking
    (ω_m ≡ 0) while the other torques on the rotor stay within that bound."""
    a = params.actuator
    m, fr, n = a.motor, a.friction, a.gear.ratio
    f_motor = fr.viscous_nm_s_per_rad / n**2  # joint-side f_t reflected (α_m = 1)
    c, j_l, mu = a.stiffness_nm_per_rad, params.link_inertia_kg_m2, fr.load_coefficient

    def parts(x):
        i, th_m, _w, th_l, _wl = x
        tau_fl = c * (th_m / n - th_l)
        drive = m.torque_constant_nm_per_a * i - fr.coulomb_asymmetry_nm - tau_fl / n
        return tau_fl, drive, fr.coulomb_nm + mu * abs(tau_fl) / n

    def rhs(_t, x, uk, lk, mode):
        i, _th, w_m, _thl, w_l = x
        tau_fl, drive, bound = parts(x)
        di = (m.supply_voltage_v * uk - m.resistance_ohm * i - m.back_emf_v_s_per_rad * w_m) \
            / m.inductance_h
        dw = 0.0 if mode == 0 else (drive - f_motor * w_m - mode * bound) / m.rotor_inertia_kg_m2
        return [di, w_m, dw, w_l, (tau_fl - lk) / j_l]

    def stops(_t, x, _uk, _lk, mode):
        return mode * x[2]  # > 0 while sliding; falls through 0 when the rotor stops

    def breaks(_t, x, _uk, _lk, _mode):
        _tau, drive, bound = parts(x)
        return abs(drive) - bound

    stops.terminal = breaks.terminal = True
    stops.direction, breaks.direction = -1.0, 1.0

    def mode_at_rest(x) -> int:
        _tau, drive, bound = parts(x)
        return 0 if abs(drive) <= bound else int(np.sign(drive))

    x, mode = np.zeros(5), 0
    out = [x]
    for k, (uk, lk) in enumerate(zip(u, load, strict=True)):
        t, t_end = k * DT_S, (k + 1) * DT_S
        while t < t_end - 1e-15:
            if mode == 0:
                mode = mode_at_rest(x)
            event = breaks if mode == 0 else stops
            sol = solve_ivp(rhs, (t, t_end), x, method="DOP853", rtol=1e-9, atol=1e-11,
                            args=(uk, lk, mode), events=event)
            x, t = sol.y[:, -1].copy(), sol.t[-1]
            if sol.status == 1:  # an event: the rotor stops, or breaks away
                if mode != 0:
                    x[2] = 0.0
                    mode = 0
                else:
                    _tau, drive, _b = parts(x)
                    mode = int(np.sign(drive))
        out.append(x)
    return np.array(out)


@pytest.fixture(scope="module")
def runs():
    u, load = _inputs()
    return {mu: (_reference(_params(mu), u, load), simulate_open_loop(u, load, DT_S, _params(mu)))
            for mu in (MU, 0.0)}


def test_agrees_with_an_independent_stick_slip_integration(runs):
    ref, sim = runs[MU]
    assert np.max(np.abs(sim.theta_l - ref[:, 3])) < LINK_TOL_RAD
    assert np.max(np.abs(sim.theta_m - ref[:, 1])) < MOTOR_TOL_RAD
    # the reference really sticks and slips, and sticks where the plant does
    stuck_ref = ref[1:, 2] == 0.0
    assert 0.1 < stuck_ref.mean() < 0.9
    stuck_sim = np.abs(sim.omega_m[1:]) < 0.05
    assert np.mean(stuck_ref == stuck_sim) > 0.95


def test_the_load_term_matters_beyond_the_tolerance(runs):
    """Without μ the reference is far from the μ run: the test above can fail."""
    ref_mu, _ = runs[MU]
    ref_0, sim_0 = runs[0.0]
    assert np.max(np.abs(ref_mu[:, 1] - ref_0[:, 1])) > 10 * MOTOR_TOL_RAD
    assert np.max(np.abs(sim_0.theta_m - ref_0[:, 1])) < MOTOR_TOL_RAD  # and μ = 0 agrees too


def _held_rotor_drift(mu: float, excess_nm: float) -> float:
    """Motor-side travel in 1 s of a rotor whose spring carries 10 N·m (link loaded to
    balance it), the motor current cancelling the spring's pull but for ``excess_nm``."""
    params = _params(mu)
    a = params.actuator
    m, n = a.motor, a.gear.ratio
    plant = build_fixture(params, BusParams(sensor_delay_s=0.0, actuator_delay_s=0.0),
                          closed_loop=False)
    plant.reset(0.0)
    tau_fl = 10.0
    plant.data.qpos[plant.rotor_qpos] = n * tau_fl / a.stiffness_nm_per_rad
    current = (tau_fl / n + a.friction.coulomb_asymmetry_nm + excess_nm) \
        / m.torque_constant_nm_per_a
    plant.data.act[plant.current_adr] = current * plant.scale
    plant.set_voltage_modulation(np.full((1, 1), current * m.resistance_ohm
                                         / m.supply_voltage_v))
    plant.set_load(np.full((1, 1), tau_fl))
    start = plant.motor_position().copy()
    plant.step(round(1.0 / plant.model.opt.timestep))
    return float(np.max(np.abs(plant.motor_position() - start)))


def test_rotor_sticks_below_the_load_dependent_breakaway():
    """Net torque 0.04 N·m: above C_t = 0.0203 but below C_t + μ·10/100 = 0.0503."""
    assert _held_rotor_drift(MU, 0.04) < CREEP_TOL_RAD
    assert _held_rotor_drift(0.0, 0.04) > 100 * CREEP_TOL_RAD  # without μ it slips
    assert _held_rotor_drift(MU, 0.06) > 100 * CREEP_TOL_RAD   # and above the bound too


def test_zero_coefficient_is_the_plant_without_the_term():
    u, load = _inputs()
    a = simulate_open_loop(u[:50], load[:50], DT_S, JointFixtureParams())
    b = simulate_open_loop(u[:50], load[:50], DT_S, _params(0.0))
    assert np.array_equal(a.theta_m, b.theta_m) and np.array_equal(a.current, b.current)


@pytest.mark.parametrize("mu", [-0.1, float("nan"), 1.5])
def test_bad_coefficient_is_refused(mu):
    from rh2_sim.errors import ParameterError
    with pytest.raises(ParameterError, match="friction.load_coefficient"):
        FrictionParams(load_coefficient=mu)
