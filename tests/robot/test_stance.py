"""Closed-form leg IK and nominal stances of every registered robot against Pinocchio's
kinematics of its generated URDF."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from rh2_sim.errors import ConfigError
from rh2_sim.robot import pose_from_soles, static_torques

IK_TOL_M = 1e-12
COM_TOL_M = 1e-9
TORQUE_TOL_NM = 1e-6
"""The CoM balancing stops within 1e-10 m: ≈ 5e-8 N·m of ankle torque."""
TRUNK_BELOW_STRAIGHT_M = 0.05
"""The IK test's trunk below its straight-leg height (RH-2: 0.83 m)."""


def _frames(pin_model, pose):
    data = pin_model.createData()
    q = pose.pinocchio_q()
    pin.framesForwardKinematics(pin_model, data, q)
    com = pin.centerOfMass(pin_model, data, q)
    return {n: data.oMf[pin_model.getFrameId(n)] for n in ("left_sole", "right_sole")}, com


def test_ik_reaches_random_sole_targets(robot, robot_pin_model):
    rng = np.random.default_rng(11)
    legs = robot.leg_geometry()
    half = legs.half_spacing_m
    trunk = np.array([0.0, 0.0, legs.hip_height_straight_m - TRUNK_BELOW_STRAIGHT_M])
    for _ in range(30):
        lo, hi = [-0.1, -0.05, 0.0], [0.1, 0.05, 0.08]  # reachable within the limits
        soles = {"left": np.array([0.0, half, 0.0]) + rng.uniform(lo, hi),
                 "right": np.array([0.0, -half, 0.0]) + rng.uniform(lo, hi)}
        pose = pose_from_soles(robot.description(), legs, trunk, soles)
        assert pose.joint_names == robot.joint_names
        frames, _ = _frames(robot_pin_model, pose)
        for side in ("left", "right"):
            f = frames[f"{side}_sole"]
            np.testing.assert_allclose(f.translation, soles[side], atol=IK_TOL_M)
            np.testing.assert_allclose(f.rotation, np.eye(3), atol=IK_TOL_M)


def test_out_of_reach_raises(robot):
    legs = robot.leg_geometry()
    half = legs.half_spacing_m
    with pytest.raises(ConfigError, match="out of reach"):
        pose_from_soles(robot.description(), legs,
                        np.array([0.0, 0.0, legs.hip_height_straight_m + 0.32]),
                        {"left": np.array([0.0, half, 0.0]),
                         "right": np.array([0.0, -half, 0.0])})


def test_standing_pose_is_crouched_and_balanced(robot, robot_pin_model):
    pose = robot.standing_pose()
    frames, com = _frames(robot_pin_model, pose)
    for f in frames.values():
        assert abs(f.translation[2]) < IK_TOL_M
    np.testing.assert_allclose(com[:2], 0.0, atol=COM_TOL_M)
    knees = pose.joint_positions_rad[[3, 9]]
    assert np.all((knees > 0.5) & (knees < 1.0))


def test_single_support_com_over_stance_sole(robot, robot_pin_model):
    pose = robot.single_support_pose("right", com_ahead_m=0.04)
    frames, com = _frames(robot_pin_model, pose)
    np.testing.assert_allclose(com[:2], frames["right_sole"].translation[:2] + [0.04, 0.0],
                               atol=COM_TOL_M)


def test_static_torques_balance_gravity_on_one_foot():
    """RH-2 (its feet's mass is centred under the ankle): with the CoM over the sole centre
    the stance ankle needs no torque; without a model the torques are RH-2's."""
    from rh2_sim.robot import robot_entry

    rh2 = robot_entry("rh2")
    pose = rh2.single_support_pose("left")
    tau = static_torques(pose, ("left_sole",))
    assert abs(tau[4]) < TORQUE_TOL_NM and abs(tau[5]) < TORQUE_TOL_NM
    np.testing.assert_array_equal(tau, static_torques(pose, ("left_sole",),
                                                      model=rh2.pinocchio_model()))
