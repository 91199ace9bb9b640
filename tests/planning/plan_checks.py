"""Checks of a plan against mathematics, shared by the test-biped and RH-2 tests."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from rh2_sim.planning import GaitPlan, HumanoidModel, Scenario, SupportPolygon, multibody_zmp_m
from rh2_sim.planning.contact_schedule import ContactSchedule
from rh2_sim.planning.ik import yaw_rotation

FK_POSITION_TOL_M = 1e-6
FK_ANGLE_TOL_RAD = 1e-6
TIME_TOL_S = 1e-9
MULTIBODY_MARGIN_M = 0.005
"""The whole-body ZMP differs from the cart-table one by the limbs' angular momentum;
it must still stay this far inside the support."""
WHOLE_BODY_RESIDUAL_M = 0.002
"""A walk's CoM is planned for the whole-body ZMP of the previous pass's IK
(``com_whole_body_zmp_passes``); the final whole-body ZMP keeps the margin to this."""


def check_forward_kinematics(scenario: Scenario, robot: HumanoidModel, plan: GaitPlan) -> None:
    model = pin.buildModelFromUrdf(str(scenario.robot.urdf_path), pin.JointModelFreeFlyer())
    data = model.createData()
    ids = {
        n: model.getFrameId(getattr(scenario.robot, n))
        for n in ("left_sole_frame", "right_sole_frame", "trunk_frame")
    }
    q_index = [model.joints[model.getJointId(j)].idx_q for j in plan.joint_names]
    schedule = ContactSchedule(plan.gait, scenario.robot.sole_length_m,
                               scenario.robot.sole_width_m)
    yaws = schedule.sole_yaws(plan.time_s)
    trunk_yaws = schedule.trunk_yaws(plan.time_s)[0]
    for k in range(plan.n_samples):
        q = plan.configuration[k].copy()
        np.testing.assert_array_equal(q[q_index], plan.q_rad[k])
        pin.framesForwardKinematics(model, data, q)
        for frame, target, yaw in (
            ("left_sole_frame", plan.left_sole_m[k], yaws["left"][0][k]),
            ("right_sole_frame", plan.right_sole_m[k], yaws["right"][0][k]),
        ):  # soles flat, turned by their (interpolated) yaw
            placement = data.oMf[ids[frame]]
            assert np.linalg.norm(placement.translation - target) < FK_POSITION_TOL_M
            rotation = yaw_rotation(yaw).T @ placement.rotation
            assert np.linalg.norm(pin.log3(rotation)) < FK_ANGLE_TOL_RAD
        trunk = data.oMf[ids["trunk_frame"]].rotation  # upright, at its planned heading
        trunk_yaw = trunk_yaws[k]
        assert np.linalg.norm(pin.log3(yaw_rotation(trunk_yaw).T @ trunk)) < FK_ANGLE_TOL_RAD
        com = pin.centerOfMass(model, data, q)
        assert np.linalg.norm(com - plan.com_m[k]) < FK_POSITION_TOL_M


def polygon_margins(plan: GaitPlan, zmp: np.ndarray) -> np.ndarray:
    return np.array(
        [SupportPolygon(plan.support_polygon_m(k)).margin_m(zmp[k]) for k in range(plan.n_samples)]
    )


def check_zmp(scenario: Scenario, robot: HumanoidModel, plan: GaitPlan) -> None:
    g = np.linalg.norm(robot.model.gravity.linear)
    lipm = plan.com_m[:, :2] - scenario.com.height_m / g * plan.com_acceleration_m_per_s2[:, :2]
    np.testing.assert_allclose(lipm, plan.zmp_m, atol=1e-12)
    margin = polygon_margins(plan, lipm)
    assert abs(margin.min() - plan.metadata["zmp_margin_achieved_m"]) < 1e-12
    whole_body = multibody_zmp_m(
        robot.model, plan.configuration, plan.generalized_velocity, plan.generalized_acceleration
    )
    np.testing.assert_array_equal(plan.whole_body_zmp_m, whole_body)  # the plan's own
    if plan.metadata.get("com_whole_body_zmp_passes", 0):  # a walk: the margin is the robot's
        assert margin.min() > 0.0
        assert (polygon_margins(plan, whole_body).min()
                >= scenario.com.zmp_margin_m - WHOLE_BODY_RESIDUAL_M)
        return
    assert margin.min() >= scenario.com.zmp_margin_m - 1e-9
    assert polygon_margins(plan, whole_body).min() >= MULTIBODY_MARGIN_M


def check_step_geometry(scenario: Scenario, plan: GaitPlan) -> None:
    timing, step = scenario.timing, scenario.step
    swing = getattr(plan, f"{step.swing_leg}_sole_m")
    stance = getattr(plan, f"{step.stance_leg}_sole_m")
    np.testing.assert_allclose(stance, np.tile(stance[0], (plan.n_samples, 1)), atol=0)
    assert abs(swing[:, 2].max() - step.lift_height_m) < 1e-4  # sampled at 2.4 ms
    assert abs(swing[-1, 0] - swing[0, 0] - step.stride_m) < 1e-12
    np.testing.assert_allclose(swing[-1, 1:], swing[0, 1:], atol=1e-12)
    t = plan.time_s
    moving = np.linalg.norm(swing - swing[0], axis=1) > 0
    landed = np.linalg.norm(swing - swing[-1], axis=1) == 0
    assert t[moving][0] > timing.lift_off_s - TIME_TOL_S
    assert t[moving][0] - timing.lift_off_s <= timing.control_dt_s + TIME_TOL_S
    assert t[~landed][-1] < timing.touchdown_s
    labels = np.array(plan.phase_labels)
    for name, start in zip(timing.phase_names, timing.phase_starts_s, strict=True):
        inside = t[labels == name]
        assert inside[0] >= start - TIME_TOL_S and inside[0] - start < timing.control_dt_s
    assert abs(t[1] - t[0] - timing.control_dt_s) < 1e-15
    assert t[-1] > timing.duration_s - timing.control_dt_s - TIME_TOL_S
    # starts and ends standing: CoM at rest over the support centres
    for k in (0, -1):
        assert np.linalg.norm(plan.com_velocity_m_per_s[k]) < 1e-9
        assert np.linalg.norm(plan.com_m[k, :2] - 0.5 * (swing[k, :2] + stance[k, :2])) < 1e-9


def check_limits(robot: HumanoidModel, plan: GaitPlan) -> None:
    assert np.all(plan.q_rad >= robot.lower_rad - 1e-9)
    assert np.all(plan.q_rad <= robot.upper_rad + 1e-9)
    assert np.all(np.abs(plan.qd_rad_per_s) <= robot.velocity_limit_rad_per_s)


def check_smoothness(plan: GaitPlan) -> None:
    """θ̇, θ̈ are the derivatives of θ, θ̇ (central differences, O(dt²)) and θ̈ is
    continuous (its steps are bounded by dt times a jerk bound)."""
    dt = plan.time_s[1] - plan.time_s[0]
    q, qd, qdd = plan.q_rad, plan.qd_rad_per_s, plan.qdd_rad_per_s2
    fd_v = (q[2:] - q[:-2]) / (2 * dt)
    assert np.abs(fd_v - qd[1:-1]).max() <= 1e-3 * max(1.0, np.abs(qd).max())
    fd_a = (qd[2:] - qd[:-2]) / (2 * dt)
    jerk_bound = np.abs(np.diff(qdd, axis=0)).max() / dt
    assert np.abs(fd_a - qdd[1:-1]).max() <= dt * jerk_bound
    assert np.abs(np.diff(qdd, axis=0)).max() <= 0.1 * max(1.0, np.abs(qdd).max())
