"""The closed-loop humanoid step: acceptance (issue 7) on one cached default run, plus
the pieces (reference interpolation, column routing, fall detection)."""

from __future__ import annotations

import json

import numpy as np
import pytest

from rh2_sim.control import GroupedController
from rh2_sim.control.base import Observation, Reference
from rh2_sim.robot import JOINT_NAMES
from rh2_sim.walk import PlanReference, run_walk
from rh2_sim.walk.metrics import summarize

ANKLE_KNEE_MAX_DEG = 1.0
FOOT_MAX_M = 0.01
INTERP_TOL = 1e-9


@pytest.fixture(scope="module")
def default_walk(default_walk_result):
    """The default walk, whole (shared with other files: tests/conftest.py)."""
    return default_walk_result, summarize(default_walk_result)


def test_ankles_and_knees_track_within_one_degree(default_walk):
    _, s = default_walk
    for side in ("left", "right"):
        for joint in ("knee", "ankle_pitch", "ankle_roll"):
            assert s["joints"][f"{side}_{joint}"]["max_abs_error_deg"] < ANKLE_KNEE_MAX_DEG


def test_swing_foot_within_one_centimetre(default_walk):
    _, s = default_walk
    assert s["foot"]["side"] == "left"
    assert s["foot"]["max_abs_error_m"]["x"] <= FOOT_MAX_M
    assert s["foot"]["max_abs_error_m"]["z"] <= FOOT_MAX_M


def test_robot_does_not_fall(default_walk):
    result, s = default_walk
    assert not s["fell"] and not s["diverged"], s["fall"]["message"]
    assert (result.bodies.foreign_contact_body < 0).all()
    # the swing foot really stepped: 0.20 m forward, apex near 0.04 m
    left = result.bodies.left_sole_m
    assert left[-1, 0] == pytest.approx(0.20, abs=FOOT_MAX_M)
    assert left[:, 2].max() == pytest.approx(0.04, abs=FOOT_MAX_M)


def test_summary_has_the_required_keys_and_all_phases(default_walk):
    _, s = default_walk
    json.dumps(s)
    assert set(s["joints"]) == set(JOINT_NAMES)
    for m in s["joints"].values():
        assert {"max_abs_error_deg", "rms_error_deg", "max_abs_spring_torque_nm"} <= set(m)
    assert set(s["timing"]) >= {"sim_time_s", "wall_time_s", "realtime_factor"}
    assert list(s["phases"]) == ["settle", "pre_roll", "maneuver", "final_double_support",
                                 "post_roll"]
    w = s["maneuver_window_s"]
    assert w[1] - w[0] == pytest.approx(0.9)  # the paper's t_f: double + single support


def test_reference_interpolation_is_exact_on_quintics():
    t = np.arange(20) * 0.0024
    c = np.array([0.1, -2.0, 3.0, 40.0, -500.0, 900.0])  # any quintic is reproduced

    def p(x, d=0):
        poly = np.polynomial.Polynomial(c).deriv(d)
        return poly(x)

    ref = PlanReference(t, p(t)[:, None], p(t, 1)[:, None], p(t, 2)[:, None])
    x = np.array([[0.0031]])
    r = ref(x)
    assert r.position_rad[0, 0] == pytest.approx(p(0.0031), abs=INTERP_TOL)
    assert r.velocity_rad_s[0, 0] == pytest.approx(p(0.0031, 1), rel=1e-7)
    assert r.acceleration_rad_s2[0, 0] == pytest.approx(p(0.0031, 2), rel=1e-6)
    before = ref(np.array([[-1.0]]))
    assert before.position_rad[0, 0] == pytest.approx(p(0.0))
    assert before.velocity_rad_s[0, 0] == 0.0


class _Echo:
    """Returns its input position plus a per-object offset."""

    name = "echo"

    def __init__(self, offset):
        self.offset = offset

    def reset(self, shape, dt_s):
        self.shape = shape

    def step(self, obs):
        v = obs.link_position_rad + self.offset
        return Reference(v, v * 0, v * 0)


def test_grouped_controller_routes_columns():
    g = GroupedController("echo", [_Echo(10.0), _Echo(20.0)], [[0, 2], [1]])
    g.reset((1, 3), 0.0024)
    ref = Reference(*(np.zeros((1, 3)),) * 3)
    out = g.step(Observation(0.0, np.array([[1.0, 2.0, 3.0]]), np.ones((1, 3), bool), ref, ref))
    np.testing.assert_array_equal(out.position_rad, [[11.0, 22.0, 13.0]])


def test_steps_block_measures_the_one_footstep_where_the_plan_put_it(default_walk):
    result, s = default_walk
    (step,) = result.plan.gait.footsteps
    (row,) = s["steps"]
    settle = result.config.settle_s
    assert row["foot"] == step.foot == "left"
    assert row["lift_off_s"] == pytest.approx(step.lift_off_s + settle, abs=1e-12)
    assert row["touchdown_s"] == pytest.approx(step.touchdown_s + settle, abs=1e-12)
    assert row["planned_position_m"] == pytest.approx(list(step.position_m[:2]), abs=1e-12)
    assert row["planned_yaw_deg"] == pytest.approx(np.degrees(step.yaw_rad), abs=1e-12)
    # the landed foothold is the recorded sole 0.1 s after touchdown, and it is close
    k = int(np.searchsorted(result.time_s, row["touchdown_s"] + 0.1 - 1e-9))
    landed = result.bodies.left_sole_m[k, :2]
    assert row["landed_position_m"] == pytest.approx(list(landed), abs=1e-12)
    assert row["landing_error_m"] == pytest.approx(
        float(np.hypot(*(landed - step.position_m[:2]))), abs=1e-12)
    assert row["landing_error_m"] < FOOT_MAX_M
    assert abs(row["landing_yaw_error_deg"]) < 1.0
    assert row["landing_yaw_error_deg"] == pytest.approx(
        row["landed_yaw_deg"] - row["planned_yaw_deg"], abs=1e-12)


def test_base_block_is_the_trunk_at_the_last_tick(default_walk):
    result, s = default_walk
    trunk = result.bodies.body_names.index("trunk")
    final = result.bodies.body_position_m[-1, trunk]
    assert s["base"]["final_position_m"] == pytest.approx(list(final), abs=1e-12)
    assert final[2] > 0.5  # standing, not on the floor
    # a half step forward: the trunk moved forward, kept its heading
    assert final[0] > result.bodies.body_position_m[0, trunk, 0]
    assert abs(s["base"]["final_yaw_deg"]) < 1.0


def test_yaw_of_a_quaternion_is_its_heading():
    from rh2_sim.walk.landings import yaw_rad

    for yaw in (-3.0, -0.5, 0.0, 0.7, 2.9):
        q = [np.cos(yaw / 2), 0.0, 0.0, np.sin(yaw / 2)]
        assert yaw_rad(np.array(q)) == pytest.approx(yaw, abs=1e-12)
    # a tilt about x does not change the heading
    tilt, yaw = 0.3, 1.2
    qz = np.array([np.cos(yaw / 2), 0.0, 0.0, np.sin(yaw / 2)])
    qx = np.array([np.cos(tilt / 2), np.sin(tilt / 2), 0.0, 0.0])
    w1, x1, y1, z1 = qz
    w2, x2, y2, z2 = qx
    q = np.array([w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2, w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
                  w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2, w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2])
    assert yaw_rad(q) == pytest.approx(yaw, abs=1e-12)


def test_console_report_prints_the_footstep_line(default_walk, capsys):
    from rh2_sim.walk.report import print_walk

    _, s = default_walk
    print_walk(s)
    out = capsys.readouterr().out
    assert f"landing error {1e3 * s['steps'][0]['landing_error_m']:.2f} mm" in out
    assert "trunk at the end" in out


def test_a_landing_after_the_recording_ends_is_null_not_made_up(default_walk, monkeypatch,
                                                                capsys):
    from rh2_sim.walk import landings
    from rh2_sim.walk.report import print_walk

    result, s = default_walk
    monkeypatch.setattr(landings, "LANDING_SETTLE_S", result.time_s[-1] + 1.0)
    (row,) = landings.step_landings(result)
    assert row["touchdown_s"] == s["steps"][0]["touchdown_s"]
    assert row["landed_position_m"] is None and row["landing_error_m"] is None
    assert row["landed_yaw_deg"] is None and row["landing_yaw_error_deg"] is None
    print_walk({**s, "steps": [row]})
    assert "landing error not measured" in capsys.readouterr().out


def test_a_walk_stopped_early_is_the_first_part_of_the_whole_walk(default_walk):
    """``run_walk(stop_s=)`` (the tests' short walks) simulates the same ticks as the whole
    walk up to its stop, bit for bit, and no further; a stop <= 0 is refused."""
    whole, _ = default_walk
    part = run_walk(whole.config, whole.plan, stop_s=1.0)
    n = part.time_s.size
    assert n == round(1.0 / whole.config.scenario.timing.control_dt_s)
    for name in ("link_rad", "error_rad", "current_a", "spring_torque_nm"):
        np.testing.assert_array_equal(getattr(part.joints, name),
                                      getattr(whole.joints, name)[:n], err_msg=name)
    np.testing.assert_array_equal(part.bodies.body_position_m, whole.bodies.body_position_m[:n])
    with pytest.raises(ValueError, match="stop_s"):
        run_walk(whole.config, whole.plan, stop_s=0.0)
