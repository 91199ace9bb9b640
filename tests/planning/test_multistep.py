"""A three-step footstep list planned on the test biped: the ZMP QP, the IK and the readers
of the plan's gait (walk windows, sizing contacts, plan.npz) work for any number of steps."""

from __future__ import annotations

import dataclasses
import json
from dataclasses import fields

import numpy as np
import pinocchio as pin
import plan_checks
import pytest
from conftest import TEST_URDF, scenario_on

from rh2_sim.errors import ConfigError
from rh2_sim.npz_header import read_header
from rh2_sim.planning import Footstep, GaitPlan, HumanoidModel, gait_from_footsteps, plan_gait
from rh2_sim.robot.sizing import gait_torques
from rh2_sim.robot.statics import inverse_dynamics_torques
from rh2_sim.walk.phases import phase_windows_s, stance_masks

ORDER = (("left", 0.10), ("right", 0.20), ("left", 0.20))
"""Each footstep: the foot and its forward displacement from the foot's start [m]; swings
of 0.5 s, 0.4 s double supports between them."""


@pytest.fixture(scope="module")
def walked():
    scenario = scenario_on("acyclic_step", TEST_URDF)
    robot = HumanoidModel(scenario.robot)
    soles = robot.neutral_soles_m()
    steps = tuple(Footstep(foot, tuple(soles[foot] + [dx, 0.0, 0.0]), 0.7 + 0.9 * k, 0.5,
                           0.04) for k, (foot, dx) in enumerate(ORDER))
    gait = gait_from_footsteps(soles, steps, 0.3, 3.6, 3.9)
    return scenario, robot, plan_gait(scenario, robot, gait)


def test_three_steps_keep_the_zmp_margin_and_reach_every_target(walked):
    scenario, robot, plan = walked
    assert plan.time_s[-1] == pytest.approx(3.9, abs=scenario.timing.control_dt_s)
    plan_checks.check_zmp(scenario, robot, plan)
    plan_checks.check_forward_kinematics(scenario, robot, plan)
    plan_checks.check_limits(robot, plan)
    plan_checks.check_smoothness(plan)


def _whole_body_deviation_m(scenario, robot, plan) -> np.ndarray:
    """RMS over the single supports of the whole-body (RNEA) ZMP's distance from the stance
    sole's centre [m], per axis (x, y)."""
    from rh2_sim.planning import ContactSchedule, multibody_zmp_m

    wb = multibody_zmp_m(robot.model, plan.configuration, plan.generalized_velocity,
                         plan.generalized_acceleration)
    schedule = ContactSchedule(plan.gait, scenario.robot.sole_length_m,
                               scenario.robot.sole_width_m)
    single = np.array([plan.gait.phases[k].kind == "single_support" for k in plan.phase])
    error = wb[single] - schedule.zmp_reference_m(plan.time_s)[single]
    return np.sqrt((error ** 2).mean(axis=0))


def test_a_walks_com_is_planned_for_the_whole_body_zmp(walked, monkeypatch):
    """The cart-table model ignores the swing leg's momentum: planned with it alone, the
    ZMP the whole body makes swings tens of mm off the stance sole's centre (the soft
    contact then tilts the robot and the next foot lands late). A walk's CoM is planned
    again with that offset: the sagittal whole-body ZMP (the swing leg's forward momentum)
    stays near the centre. (Laterally the ZMP crosses between the soles at the ends of each
    single support, within the margin either way.)"""
    from rh2_sim.planning import planner

    scenario, robot, plan = walked
    assert plan.metadata["com_whole_body_zmp_passes"] == planner.WHOLE_BODY_ZMP_PASSES >= 1
    monkeypatch.setattr(planner, "WHOLE_BODY_ZMP_PASSES", 0)
    cart_table = plan_gait(scenario, robot, plan.gait)
    assert cart_table.metadata["com_whole_body_zmp_passes"] == 0
    before = _whole_body_deviation_m(scenario, robot, cart_table)
    after = _whole_body_deviation_m(scenario, robot, plan)
    assert after[0] < 0.5 * before[0], (before, after)


def test_soles_follow_the_footsteps(walked):
    _, _, plan = walked
    gait = plan.gait
    np.testing.assert_array_equal(plan.phase, gait.phase_index(plan.time_s))
    soles = {"left": plan.left_sole_m, "right": plan.right_sole_m}
    for foot, sole in soles.items():
        last = [dx for f, dx in ORDER if f == foot][-1]
        np.testing.assert_allclose(sole[-1, 0] - sole[0, 0], last, atol=1e-12)
    stance = stance_masks(gait, plan.phase)
    for foot, sole in soles.items():  # a sole on the ground does not move
        resting = stance[foot]
        assert resting.sum() > 0 and (~resting).sum() > 0
        for k in range(len(gait.phases)):
            on = sole[(plan.phase == k) & resting]
            if on.size:
                np.testing.assert_allclose(on, np.tile(on[0], (len(on), 1)), atol=1e-14)
        assert sole[~resting, 2].max() > 0.03  # and lifts when it swings
    # the CoM ends over the middle of the new support
    np.testing.assert_allclose(plan.com_m[-1, :2],
                               0.5 * (plan.left_sole_m[-1, :2] + plan.right_sole_m[-1, :2]),
                               atol=1e-9)


def test_walk_windows_come_from_the_plans_gait(walked):
    _, _, plan = walked
    w = phase_windows_s(plan.gait, 0.6)
    assert list(w) == ["settle", "pre_roll", "maneuver", "final_double_support", "post_roll"]
    assert w["maneuver"] == pytest.approx((0.9, 0.6 + plan.gait.footsteps[-1].touchdown_s))
    spans = list(w.values())
    assert all(a[1] == pytest.approx(b[0]) for a, b in zip(spans, spans[1:], strict=False))
    assert spans[-1][1] > 0.6 + plan.gait.duration_s


def test_sizing_carries_each_single_support_on_its_own_stance_sole(walked):
    """Step 1 swings the right foot: the left sole alone carries the robot then."""
    scenario, _, plan = walked
    model = pin.buildModelFromUrdf(str(scenario.robot.urdf_path), pin.JointModelFreeFlyer())
    phase = plan.gait.phase_names.index("single_support_1")
    assert plan.gait.phases[phase].stance_foot == "left"
    k = int(np.flatnonzero(plan.phase == phase)[20])
    one = GaitPlan(**{f.name: getattr(plan, f.name)[k:k + 1] for f in fields(GaitPlan)
                      if f.name not in ("joint_names", "gait", "metadata")},
                   joint_names=plan.joint_names, gait=plan.gait, metadata=plan.metadata)
    peak = np.array(gait_torques("one", one, model).peak_nm)
    v = [model.joints[model.getJointId(n)].idx_v - 6 for n in plan.joint_names]
    q, qd, qdd = plan.configuration[k], plan.generalized_velocity[k], \
        plan.generalized_acceleration[k]
    left = np.abs(inverse_dynamics_torques(model, q, qd, qdd, ("left_sole",))[v])
    right = np.abs(inverse_dynamics_torques(model, q, qd, qdd, ("right_sole",))[v])
    np.testing.assert_allclose(peak, left, atol=1e-9)
    assert np.abs(peak - right).max() > 1.0


def test_plan_npz_keeps_the_gait_and_refuses_a_plan_without_one(walked, tmp_path):
    _, _, plan = walked
    path = plan.save(tmp_path / "plan.npz")
    assert read_header(path)["phase_names"] == list(plan.phase_names)
    assert GaitPlan.load(path).gait == plan.gait
    with np.load(path) as npz:
        arrays = {k: npz[k] for k in npz.files}
    header = json.loads(str(arrays.pop("header")))
    del header["gait"]
    np.savez(tmp_path / "old.npz", header=np.array(json.dumps(header)), **arrays)
    with pytest.raises(ConfigError, match="no 'gait'"):
        GaitPlan.load(tmp_path / "old.npz")
    header["gait"] = plan.gait.to_dict()  # a plan from before its whole-body ZMP was kept
    del arrays["whole_body_zmp_m"]
    np.savez(tmp_path / "older.npz", header=np.array(json.dumps(header)), **arrays)
    with pytest.raises(ConfigError, match="no 'whole_body_zmp_m'.*plan it again"):
        GaitPlan.load(tmp_path / "older.npz")


def test_a_turned_footstep_is_planned_with_its_yaw(walked):
    """The planner no longer refuses turned footsteps: the first step lands turned 0.3 rad
    and the IK reaches it (the FK check compares every sole with its yaw)."""
    scenario, robot, plan = walked
    step = dataclasses.replace(plan.gait.footsteps[0], yaw_rad=0.3)
    gait = dataclasses.replace(plan.gait, footsteps=(step, *plan.gait.footsteps[1:]))
    turned = plan_gait(scenario, robot, gait)
    plan_checks.check_forward_kinematics(scenario, robot, turned)
    model, data = robot.model, robot.data
    landed = int(np.searchsorted(turned.time_s, step.touchdown_s + 0.05))  # resting turned
    pin.framesForwardKinematics(model, data, turned.configuration[landed])
    left = data.oMf[robot.frame_id[scenario.robot.left_sole_frame]].rotation
    assert np.arctan2(left[1, 0], left[0, 0]) == pytest.approx(0.3, abs=1e-9)
    # the trunk heads as ContactSchedule.trunk_yaws says: the turn spread from mid double
    # support to mid double support, not kept midway between the soles during the swing
    from rh2_sim.planning import ContactSchedule

    schedule = ContactSchedule(gait, scenario.robot.sole_length_m, scenario.robot.sole_width_m)
    quat = turned.configuration[:, 3:7]  # x, y, z, w of the free-flyer base (the trunk)
    trunk = 2.0 * np.arctan2(quat[:, 2], quat[:, 3])
    assert np.abs(trunk - schedule.trunk_yaws(turned.time_s)[0]).max() < 1e-4
    mid = 0.5 * sum(schedule.sole_yaws(turned.time_s)[f][0] for f in ("left", "right"))
    assert np.abs(trunk - mid).max() > 0.02


def test_a_moving_span_off_the_planning_grid_is_refused_before_planning(walked):
    scenario, robot, plan = walked
    soles = {h.foot: np.array(h.position_m) for h in plan.gait.initial_footholds}
    gait = gait_from_footsteps(soles, plan.gait.footsteps, 0.3, 3.605, 3.9)
    with pytest.raises(ConfigError, match="moving span.*whole multiple of timing.planning_dt_s"):
        plan_gait(scenario, robot, gait)
