"""The winding-temperature model (MuJoCo's dcmotor thermal state plus the housing node,
rh2_sim.plant.thermal) against closed-form solutions and an independent integration."""

from __future__ import annotations

from dataclasses import replace

import mujoco
import numpy as np
import pytest
import scipy.integrate
import scipy.linalg

from rh2_sim.errors import ParameterError
from rh2_sim.params import BusParams, JointFixtureParams, MotorParams
from rh2_sim.params.thermal import ThermalConditions, ThermalParams
from rh2_sim.plant import build_fixture

DT_S = 1e-3
TICK_STEPS = 5
"""Housing update every 5 physics steps (a 5 ms control tick)."""
FAST = ThermalParams(winding_housing_k_per_w=2.0, housing_ambient_k_per_w=5.0,
                     winding_time_constant_s=0.05, housing_time_constant_s=0.5,
                     max_winding_temperature_c=155.0)
"""Time constants shrunk 1000× so the whole rise fits in a few seconds of simulation."""


def _locked_plant(thermal: ThermalParams | None, conditions: ThermalConditions | None,
                  physics_step_s: float = DT_S):
    """Open-loop fixture whose rotor cannot turn (J_m = 1e6): i = V/R(T) after L/R. The
    default motor (Table 2, K_t ≠ K_b) has MuJoCo's current scale s ≈ 1.8, so the s²
    correction of the copper loss is exercised."""
    motor = replace(MotorParams(), rotor_inertia_kg_m2=1e6, thermal=thermal)
    base = JointFixtureParams()
    params = replace(base, actuator=replace(base.actuator, motor=motor))
    bus = BusParams(sensor_delay_s=0.0, actuator_delay_s=0.0)  # the voltage acts at once
    plant = build_fixture(params, bus, closed_loop=False, physics_step_s=physics_step_s,
                          thermal=conditions)
    plant.reset(0.0)
    return plant, motor


def _run(plant, u_m: float, duration_s: float, tick_steps: int = TICK_STEPS
         ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Hold the modulation ``u_m``; return tick times [s], T_w [°C] and i [A] per tick."""
    n = round(duration_s / (plant.model.opt.timestep * tick_steps))
    t, temp, cur = np.zeros(n + 1), np.zeros(n + 1), np.zeros(n + 1)
    thermal = plant.thermal is not None
    temp[0] = plant.winding_temperature_c()[0, 0] if thermal else np.nan
    for k in range(1, n + 1):
        plant.set_voltage_modulation(np.full((1, 1), u_m))
        plant.step(tick_steps)
        t[k] = plant.time_s
        temp[k] = plant.winding_temperature_c()[0, 0] if thermal else np.nan
        cur[k] = plant.current_a()[0, 0]
    return t, temp, cur


def test_constant_current_rises_as_the_closed_form_to_p_times_r_th():
    """α = 0: a constant current, so a constant copper loss P = i² R. The linear two-body
    network's solution is exp(A t) (closed form); T_w → T_a + P (R_th1 + R_th2)."""
    th = replace(FAST, temperature_coefficient_per_k=0.0)
    cond = ThermalConditions(ambient_c=25.0)
    plant, motor = _locked_plant(th, cond)
    u = 0.4
    t, temp, cur = _run(plant, u, 4.0)
    i = motor.supply_voltage_v * u / motor.resistance_ohm
    assert cur[-1] == pytest.approx(i, rel=1e-6)
    p = i * i * motor.resistance_ohm
    c_w, c_h = th.winding_capacity_j_per_k, th.housing_capacity_j_per_k
    r1, r2 = th.winding_housing_k_per_w, th.housing_ambient_k_per_w
    a = np.array([[-1 / (r1 * c_w), 1 / (r1 * c_w)],
                  [1 / (r1 * c_h), -(1 / r1 + 1 / r2) / c_h]])
    steady = np.linalg.solve(a, [-p / c_w, 0.0])  # rise above ambient at t → ∞
    assert steady[0] == pytest.approx(p * (r1 + r2), rel=1e-12)
    rise = ((np.eye(2) - scipy.linalg.expm(a * t[:, None, None])) @ steady)[:, 0]
    delta_t = p * (r1 + r2)
    np.testing.assert_allclose(temp - 25.0, rise, atol=0.01 * delta_t)
    assert temp[-1] - 25.0 == pytest.approx(delta_t, rel=0.01)
    # the first, fast exponential alone: the winding's rise over the housing ≈ P R_th1
    assert temp[60] - 25.0 == pytest.approx(rise[60], rel=0.01)


def test_hot_winding_lowers_the_locked_rotor_current():
    """At 125 °C the locked-rotor current is V / (R_m (1 + α (125 − 25))), not V / R_m."""
    slow = replace(FAST, winding_time_constant_s=1e4, housing_time_constant_s=1e6)
    hot = ThermalConditions(ambient_c=125.0)
    u = 0.5
    plant, motor = _locked_plant(slow, hot)
    _, temp, cur = _run(plant, u, 0.05)
    v = motor.supply_voltage_v * u
    assert temp[-1] == pytest.approx(125.0, abs=0.05)
    r_hot = slow.resistance_ohm(motor.resistance_ohm, temp[-1])
    assert r_hot == pytest.approx(motor.resistance_ohm * 1.39, rel=1e-3)
    assert cur[-1] == pytest.approx(v / r_hot, rel=1e-5)
    cold, _ = _locked_plant(None, None)
    _, _, cur_off = _run(cold, u, 0.05)
    assert cur_off[-1] == pytest.approx(v / motor.resistance_ohm, rel=1e-6)


def test_two_body_model_with_r_of_t_matches_solve_ivp():
    """Locked rotor, constant voltage: the copper loss i² R(T_w) falls as the winding
    heats. The plant's T_w(t) against scipy's RK45 of the two-body equations with the
    armature current L di/dt = V − R(T_w) i (its 0.27 ms rise delays the heating), from
    40 °C at 20 °C ambient."""
    cond = ThermalConditions(ambient_c=20.0, initial_temperature_c=40.0)
    plant, motor = _locked_plant(FAST, cond, physics_step_s=1e-4)
    u = 0.4
    t, temp, cur = _run(plant, u, 3.0, tick_steps=50)
    v, r0, ind = motor.supply_voltage_v * u, motor.resistance_ohm, motor.inductance_h
    c_w, c_h = FAST.winding_capacity_j_per_k, FAST.housing_capacity_j_per_k
    r1, r2 = FAST.winding_housing_k_per_w, FAST.housing_ambient_k_per_w

    def rhs(_t, y):
        t_w, t_h, i = y
        r = FAST.resistance_ohm(r0, t_w)
        return [(i * i * r - (t_w - t_h) / r1) / c_w,
                ((t_w - t_h) / r1 - (t_h - 20.0) / r2) / c_h,
                (v - r * i) / ind]
    sol = scipy.integrate.solve_ivp(rhs, (0.0, t[-1]), [40.0, 40.0, 0.0], t_eval=t,
                                    method="LSODA", rtol=1e-10, atol=1e-10)
    rise = sol.y[0].max() - 20.0
    np.testing.assert_allclose(temp, sol.y[0], atol=1e-3 * rise)
    np.testing.assert_allclose(cur[1:], sol.y[2][1:], rtol=1e-3)
    assert temp[-1] - 20.0 > 0.9 * rise  # near its steady state, well above the start


def test_thermal_off_has_no_thermal_state():
    plant, _ = _locked_plant(FAST, None)
    assert plant.thermal is None and plant.model.na == 1
    with pytest.raises(ValueError, match="no thermal model"):
        plant.winding_temperature_c()


@pytest.mark.parametrize("field, value", [
    ("winding_housing_k_per_w", -1.0), ("housing_ambient_k_per_w", 0.0),
    ("winding_time_constant_s", float("nan")), ("housing_time_constant_s", -5.0),
    ("max_winding_temperature_c", float("inf")), ("temperature_coefficient_per_k", -0.1),
])
def test_bad_thermal_constants_are_refused(field, value):
    with pytest.raises(ParameterError, match=field):
        replace(FAST, **{field: value})


def test_a_limit_below_the_ambient_is_refused_before_building():
    with pytest.raises(ParameterError, match="max_winding_temperature_c.*ambient_c"):
        _locked_plant(replace(FAST, max_winding_temperature_c=20.0),
                      ThermalConditions(ambient_c=25.0))
    with pytest.raises(ParameterError, match="initial_temperature_c"):
        ThermalConditions(ambient_c=25.0, initial_temperature_c=float("nan"))


def test_copper_loss_is_integrated_at_every_physics_step():
    """Closed loop (the driver's Siciliano loop, a 2 Hz set-point and a load): over 2000
    physics steps the winding's energy balance C_w ΔT_w + Σ (T_w − T_h)/R_th1 dt equals
    Σ i² R(T_w) dt of the current at every physics step (MuJoCo's explicit step heats with
    the state at the step's start), to rounding, with the current scale s ≈ 1.8 of the
    default motor. The heat is the physics step's, not the control tick's."""
    motor = replace(MotorParams(), thermal=FAST)
    base = JointFixtureParams()
    params = replace(base, actuator=replace(base.actuator, motor=motor))
    plant = build_fixture(params, physics_step_s=2e-4,
                          thermal=ThermalConditions(ambient_c=25.0))
    plant.reset(0.0)
    plant.set_load(np.full((1, 1), 2.0))
    dt, n_tick, tick = 2e-4, 200, 10
    cur, t_w, t_h = [plant.current_a()[0, 0]], [plant.winding_temperature_c()[0, 0]], \
        [plant.thermal.housing_c[0, 0]]
    for k in range(n_tick):
        t = k * tick * dt
        w = 2 * np.pi * 2.0
        plant.set_command(np.full((1, 1), 0.3 * np.sin(w * t)),
                          np.full((1, 1), 0.3 * w * np.cos(w * t)),
                          np.full((1, 1), -0.3 * w * w * np.sin(w * t)))
        for s in range(tick):  # Plant.step(tick) unrolled to read every physics step
            mujoco.mj_step(plant.model, plant.data)
            if s == tick - 1:
                plant.thermal.advance(tick * dt)
            cur.append(plant.current_a()[0, 0])
            t_w.append(plant.winding_temperature_c()[0, 0])
            t_h.append(plant.thermal.housing_c[0, 0])
    cur, t_w, t_h = np.array(cur), np.array(t_w), np.array(t_h)
    r = FAST.resistance_ohm(motor.resistance_ohm, t_w[:-1])
    heat = np.sum(cur[:-1] ** 2 * r) * dt
    balance = (FAST.winding_capacity_j_per_k * (t_w[-1] - t_w[0])
               + np.sum(t_w[:-1] - t_h[:-1]) / FAST.winding_housing_k_per_w * dt)
    assert heat > 1.0  # joules: the loop really works
    assert balance == pytest.approx(heat, rel=1e-9)  # measured: 6e-16

