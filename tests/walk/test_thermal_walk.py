"""The winding-temperature model in a walk (issue 17): reported per joint, warned about
above the limit, and the winding's heating equal to an independent integration of the
recorded copper loss. One walk (the default step) from a winding 0.1 K below its limit."""

from __future__ import annotations

import json

import numpy as np
import pytest
import scipy.integrate

from rh2_sim.params.thermal import ThermalConditions
from rh2_sim.planning import load_scenario
from rh2_sim.robot import load_actuators
from rh2_sim.walk import WalkConfig, run_walk
from rh2_sim.walk.metrics import summarize
from rh2_sim.walk.thermal import over_limit_warnings

AMBIENT_C, START_C, LIMIT_C = 25.0, 154.9, 155.0


@pytest.fixture(scope="module")
def hot_walk():
    config = WalkConfig(scenario=load_scenario("gaits/acyclic_step.toml"),
                        thermal=ThermalConditions(AMBIENT_C, START_C))
    result = run_walk(config)
    return result, summarize(result)


def test_summary_reports_every_joint(hot_walk):
    result, s = hot_walk
    json.dumps(s)
    thermal = s["thermal"]
    assert thermal["conditions"] == {"ambient_c": AMBIENT_C, "initial_temperature_c": START_C}
    assert result.winding_temperature_c.shape == (result.time_s.size, 12)
    assert result.winding_temperature_c[0] == pytest.approx(np.full(12, START_C), abs=1e-9)
    for name, joint in s["joints"].items():
        peak = joint["peak_winding_temperature_c"]
        assert peak == thermal["joints"][name]["peak_winding_temperature_c"]
        assert peak >= START_C - 1e-9
        assert thermal["joints"][name]["max_winding_temperature_c"] == LIMIT_C
        assert thermal["joints"][name]["over_limit"] == (peak > LIMIT_C)


def test_a_warning_names_each_joint_over_its_limit(hot_walk):
    _, s = hot_walk
    over = [n for n, j in s["thermal"]["joints"].items() if j["over_limit"]]
    assert "right_knee" in over and len(over) < 12  # the most loaded, not every joint
    lines = over_limit_warnings(s)
    assert [ln.split()[1] for ln in lines] == over
    assert all(ln.startswith("warning: ") and "above its limit 155.0 °C" in ln for ln in lines)
    off = {k: v for k, v in s.items() if k != "thermal"}
    assert over_limit_warnings(off) == []


def test_knee_heating_matches_an_integration_of_its_recorded_current(hot_walk):
    """T_w of the right knee from scipy's integration of the two-body equations driven by
    i(t)² R(T_w), i the recorded current (per tick, linearly interpolated): within 3 % of
    the rise (the recording samples i once per control tick, the plant per physics step)."""
    result, _ = hot_walk
    j = list(result.legs.joint_names).index("right_knee")
    t, i = result.time_s, result.joints.current_a[:, 0, j]
    motor = load_actuators()["right_knee"].params.motor
    th = motor.thermal
    c_w, c_h = th.winding_capacity_j_per_k, th.housing_capacity_j_per_k
    r1, r2 = th.winding_housing_k_per_w, th.housing_ambient_k_per_w

    def rhs(tk, y):
        cur = np.interp(tk, t, i)
        p = cur * cur * th.resistance_ohm(motor.resistance_ohm, y[0])
        return [(p - (y[0] - y[1]) / r1) / c_w,
                ((y[0] - y[1]) / r1 - (y[1] - AMBIENT_C) / r2) / c_h]
    sol = scipy.integrate.solve_ivp(rhs, (0.0, t[-1]), [START_C, START_C], max_step=2e-3,
                                    rtol=1e-9, atol=1e-9)
    rise = sol.y[0][-1] - START_C
    assert rise > 1.0
    assert result.winding_temperature_c[-1, j] - START_C == pytest.approx(rise, rel=0.03)


def test_print_thermal_warns_on_stderr(hot_walk, capsys):
    from rh2_sim.walk.thermal import print_thermal

    _, s = hot_walk
    print_thermal(s)
    out, err = capsys.readouterr()
    assert out.startswith("winding temperature (ambient 25 °C, start 154.9 °C), peak: ")
    assert err.splitlines() == over_limit_warnings(s)


@pytest.mark.parametrize("argv, expected", [
    ([], None),
    (["--thermal", "off"], None),
    (["--thermal", "on"], ThermalConditions(25.0, 25.0)),
    (["--ambient-c", "30"], ThermalConditions(30.0, 30.0)),
    (["--initial-temperature-c", "60"], ThermalConditions(25.0, 60.0)),
    (["--thermal", "on", "--ambient-c", "-5", "--initial-temperature-c", "10"],
     ThermalConditions(-5.0, 10.0)),
])
def test_the_options_turn_the_model_on(argv, expected):
    import argparse

    from rh2_sim.commands.options import add_thermal_arguments, thermal_conditions

    parser = argparse.ArgumentParser()
    add_thermal_arguments(parser)
    assert thermal_conditions(parser.parse_args(argv)) == expected
