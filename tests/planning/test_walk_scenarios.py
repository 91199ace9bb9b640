"""Walk scenarios: the [walk] generator, the explicit [[footsteps]] list, their validation,
and a short turning walk planned on the test biped with the soles reaching their yaws."""

from __future__ import annotations

import math
import re

import numpy as np
import pinocchio as pin
import plan_checks
import pytest
from conftest import RH2_URDF, TEST_URDF

from rh2_sim.config import loads_toml
from rh2_sim.errors import ConfigError
from rh2_sim.planning import HumanoidModel, plan_gait
from rh2_sim.planning.footstep_limits import check_footsteps, step_limits
from rh2_sim.planning.infeasible import InfeasiblePlanError
from rh2_sim.planning.scenario_loader import scenario_from_dict, scenario_to_toml
from rh2_sim.planning.walk_gait import scenario_gait

SOLES = {"left": np.array([0.0, 0.145, 0.0]), "right": np.array([0.0, -0.145, 0.0])}
TIMING = {"pre_roll_s": 0.2, "double_support_s": 0.3, "single_support_s": 0.5,
          "final_double_support_s": 0.6, "post_roll_s": 0.1}


def walk_scenario(walk=None, footsteps=None, urdf=TEST_URDF):
    data = {"timing": dict(TIMING), "robot": {"urdf_path": str(urdf)}}
    if walk is not None:
        data["walk"] = walk
    if footsteps is not None:
        data["footsteps"] = footsteps
    return scenario_from_dict(data)


def test_straight_walk_footholds_and_timing():
    sc = walk_scenario({"steps": 4, "step_length_m": 0.12, "first_swing_leg": "right",
                        "double_support_s": 0.2, "lift_height_m": 0.03})
    gait = scenario_gait(sc, SOLES)
    steps = gait.footsteps
    assert [s.foot for s in steps] == ["right", "left", "right", "left"]
    # successive footholds 0.12 m apart; the 4th closes the stance beside the 3rd
    np.testing.assert_allclose([s.position_m[0] for s in steps], [0.12, 0.24, 0.36, 0.36],
                               atol=1e-12)
    np.testing.assert_allclose([s.position_m[1] for s in steps],
                               [-0.145, 0.145, -0.145, 0.145], atol=1e-12)
    assert all(s.yaw_rad == 0.0 and s.lift_height_m == 0.03 for s in steps)
    # first weight shift [timing] 0.3 s, then 0.5 s swings with [walk]'s 0.2 s between
    np.testing.assert_allclose([s.lift_off_s for s in steps], [0.5, 1.2, 1.9, 2.6])
    assert all(s.swing_duration_s == 0.5 for s in steps)
    assert gait.duration_s == pytest.approx(3.1 + 0.6 + 0.1)
    assert gait.phases[0].stop_s == 0.2 and gait.phases[-1].start_s == pytest.approx(3.7)


def test_turning_walk_turns_the_walking_frame_each_step():
    turn, length, n = 20.0, 0.1, 5
    sc = walk_scenario({"steps": n, "step_length_m": length, "step_width_m": 0.01,
                        "turn_deg_per_step": turn})
    steps = scenario_gait(sc, SOLES).footsteps
    yaws = [math.degrees(s.yaw_rad) for s in steps]
    np.testing.assert_allclose(yaws, [20, 40, 60, 80, 80], atol=1e-12)
    # each foothold is the walking frame's origin ± 0.145 m along the frame's y axis; the
    # frame moves (length, width) in its axes before turning
    frames = []
    for s in steps:
        side = 0.145 if s.foot == "left" else -0.145
        frames.append(np.array(s.position_m[:2]) - side * np.array([-math.sin(s.yaw_rad),
                                                                    math.cos(s.yaw_rad)]))
    moves = np.diff(np.vstack([[0.0, 0.0], frames]), axis=0)
    for k, d in enumerate(moves[:-1]):
        h = math.radians(turn * k)  # the heading before the move
        local = [math.cos(h) * d[0] + math.sin(h) * d[1], -math.sin(h) * d[0] + math.cos(h) * d[1]]
        np.testing.assert_allclose(local, [length, 0.01], atol=1e-12)
    np.testing.assert_allclose(moves[-1], 0.0, atol=1e-12)  # the closing step


def test_explicit_footsteps_with_per_step_timing():
    sc = walk_scenario(footsteps=[
        {"foot": "left", "x_m": 0.1, "y_m": 0.15, "yaw_deg": 10.0},
        {"foot": "right", "x_m": 0.2, "y_m": -0.12, "single_support_s": 0.6,
         "double_support_s": 0.4, "lift_height_m": 0.02}])
    steps = scenario_gait(sc, SOLES).footsteps
    np.testing.assert_allclose(steps[0].position_m, [0.1, 0.15, 0.0])
    assert steps[0].yaw_rad == pytest.approx(math.radians(10.0))
    assert (steps[0].lift_off_s, steps[0].swing_duration_s) == (0.5, 0.5)
    assert (steps[1].lift_off_s, steps[1].swing_duration_s) == (pytest.approx(1.4), 0.6)
    assert (steps[0].lift_height_m, steps[1].lift_height_m) == (0.04, 0.02)


def test_walk_scenarios_write_and_read_back():
    for sc in (walk_scenario({"steps": 3, "turn_deg_per_step": 5.0}),
               walk_scenario(footsteps=[{"foot": "left", "x_m": 0.1, "y_m": 0.15}])):
        text = scenario_to_toml(sc)
        assert "[step]" not in text
        assert scenario_from_dict(loads_toml(text, "resolved scenario")) == sc


@pytest.mark.parametrize("data, message", [
    ({"step": {}, "walk": {}}, "exactly one of [step], [walk], [[footsteps]]"),
    ({"walk": {}, "footsteps": [{"foot": "left", "x_m": 0, "y_m": 0.1}]}, "exactly one"),
    ({"walk": {"step_lenght_m": 0.1}}, "did you mean 'step_length_m'"),
    ({"footsteps": [{"foot": "left", "x_m": 0, "y_m": 0.1, "yaw": 1}]},
     "unknown key 'yaw' in [footsteps[0]]"),
    ({"footsteps": [{"foot": "left", "x_m": 0, "y_m": 0.1, "single_support_s": -1.0}]},
     "footsteps[0].single_support_s = -1.0 is invalid"),
    ({"walk": {"double_support_s": math.nan}}, "walk.double_support_s = nan is invalid"),
    ({"walk": {"single_support_s": 0.505}}, "whole multiple of timing.planning_dt_s"),
    ({"walk": {"steps": 0}}, "walk.steps = 0 is invalid"),
    ({"footsteps": []}, "non-empty array of tables"),
])
def test_bad_walk_sections_are_refused_in_one_line(data, message):
    with pytest.raises(ConfigError) as exc:
        scenario_from_dict({"robot": {"urdf_path": str(TEST_URDF)}, **data})
    assert message in str(exc.value) and "\n" not in str(exc.value)


@pytest.fixture(scope="module")
def biped():
    sc = walk_scenario({"steps": 2})
    return HumanoidModel(sc.robot)


def test_step_limits_come_from_the_legs(biped):
    limits = step_limits(walk_scenario({"steps": 2}), biped)
    # test biped: hip-pitch axis to sole with straight legs = thigh + shank + ankle-to-sole
    assert limits.leg_length_m == pytest.approx(0.33 + 0.30 + 0.12, abs=1e-9)
    assert limits.max_length_m == pytest.approx(0.4 * limits.leg_length_m)
    assert limits.min_width_m == 0.12  # robot.sole_width_m
    assert limits.max_yaw_rad == pytest.approx(0.8)  # the URDF's hip-yaw range


@pytest.mark.parametrize("walk, footsteps, message", [
    (None, [{"foot": "left", "x_m": 0.0, "y_m": -0.05}], "the feet would cross"),
    (None, [{"foot": "right", "x_m": 0.1, "y_m": 0.1}], "the feet would cross"),
    ({"step_length_m": 0.31}, None, "step length"),
    ({"step_width_m": 0.2}, None, "beyond the legs' reach"),
    ({"turn_deg_per_step": 46.0}, None, "hip-yaw joints' URDF range"),
])
def test_footsteps_the_legs_cannot_take_are_refused(biped, walk, footsteps, message):
    sc = walk_scenario(walk, footsteps)
    with pytest.raises(ConfigError, match=message):
        check_footsteps(sc, biped)


def test_a_turning_three_step_walk_reaches_its_yawed_footholds(biped):
    sc = walk_scenario({"steps": 3, "step_length_m": 0.08, "turn_deg_per_step": 15.0})
    check_footsteps(sc, biped)
    plan = plan_gait(sc, biped)
    plan_checks.check_forward_kinematics(sc, biped, plan)  # every sole at its yaw, 1e-6
    plan_checks.check_zmp(sc, biped, plan)
    plan_checks.check_limits(biped, plan)
    plan_checks.check_smoothness(plan)  # the yaw rates in the task rates match the IK
    model, data = biped.model, biped.data
    pin.framesForwardKinematics(model, data, plan.configuration[-1])
    for step in plan.gait.footsteps[-2:]:  # where each foot rests at the end
        placement = data.oMf[biped.frame_id[sc.robot.sole_frame(step.foot)]]
        yaw = math.atan2(placement.rotation[1, 0], placement.rotation[0, 0])
        assert yaw == pytest.approx(math.radians(30.0), abs=1e-6)
        np.testing.assert_allclose(placement.translation, step.position_m, atol=1e-6)


def test_a_walk_too_fast_for_the_joints_is_refused_naming_joint_time_and_limit(biped):
    sc = walk_scenario({"steps": 3, "step_length_m": 0.25, "single_support_s": 0.1})
    with pytest.raises(InfeasiblePlanError) as exc:
        plan_gait(sc, biped)
    message = str(exc.value)
    assert re.fullmatch(r"\w+ needs [\d.]+ rad/s at t = [\d.]+ s \(single_support(_\d)?\), "
                        r"above its URDF velocity limit 8 rad/s; slow the gait down", message)


def test_the_scenario_knows_its_walks_duration():
    """The walk's simulated time and memory check use the walk's duration, not [timing]'s
    one-step duration (the original WalkConfig.duration_s gave 2.1 s + settle for any
    walk)."""
    from rh2_sim.walk.config import WalkConfig

    for sc in (walk_scenario({"steps": 5, "double_support_s": 0.2}, urdf=RH2_URDF),
               walk_scenario(footsteps=[{"foot": "left", "x_m": 0.1, "y_m": 0.15,
                                         "single_support_s": 0.7}], urdf=RH2_URDF)):
        gait = scenario_gait(sc, SOLES)
        assert sc.plan_duration_s == pytest.approx(gait.duration_s, abs=1e-12)
        config = WalkConfig(scenario=sc)
        assert config.duration_s == pytest.approx(
            config.settle_s + gait.duration_s + sc.timing.control_dt_s)
    step = walk_scenario()
    assert step.plan_duration_s == step.timing.duration_s


def test_gait_torques_are_planned_once_per_file_content(tmp_path, monkeypatch):
    """`model --check` and the sizing tests plan every shipped gait, walks included: the
    torques are kept per process for the same file bytes, and a changed file plans again."""
    from rh2_sim.planning import robot_gaits

    calls = []
    real = robot_gaits.plan_gait
    monkeypatch.setattr(robot_gaits, "plan_gait", lambda sc: calls.append(sc.name) or real(sc))
    path = tmp_path / "g.toml"
    path.write_text(f'[robot]\nurdf_path = "{TEST_URDF}"\n[walk]\nsteps = 1\n'
                    'step_length_m = 0.05\n', encoding="utf-8")
    first = robot_gaits.planned_gait_torques(path)
    assert robot_gaits.planned_gait_torques(path) is first and calls == ["g"]
    path.write_text(path.read_text(encoding="utf-8").replace("0.05", "0.06"), encoding="utf-8")
    assert robot_gaits.planned_gait_torques(path) != first and calls == ["g", "g"]
