"""The sole tilt compensation (rh2_sim/balance/posture.py): the measured sole tilt against
Pinocchio's kinematics, its independence of the ankle's own correction, the law's response
on synthetic inputs, and in the loop on the paper's step (MuJoCo's true state is read here,
in a test, only)."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pinocchio as pin
import pytest

from rh2_sim.balance.posture import (
    SOLE_TILT_MIN_FORCE_N,
    SoleTiltCompensation,
    SoleTiltLinearisation,
    linearise_sole_tilt,
    measured_sole_tilt_rad,
    sole_tilt_stiffness_n_m_per_rad,
)
from rh2_sim.planning import load_scenario, plan_gait
from rh2_sim.planning.multibody_zmp import multibody_zmp_m
from rh2_sim.robot.contact import STANDARD_GRAVITY_M_S2, ContactParams
from rh2_sim.robot.registry import robot_entry

N_J = 3


def _quat_wxyz(axis: tuple[float, float, float], angle_rad: float) -> np.ndarray:
    a = np.asarray(axis, dtype=float) * math.sin(angle_rad / 2)
    return np.array([math.cos(angle_rad / 2), *a])


def _synthetic(jacobian: np.ndarray | None = None, ground=(True, False),
               planned_tilt=((0.0, 0.0), (0.0, 0.0))) -> SoleTiltLinearisation:
    """One plan sample, soles aligned with the trunk, upright; joint 0 turns the left sole
    about its own x by ``jacobian`` (default none); ``planned_tilt`` the plan's contact
    tilt (2 feet, roll and pitch) [rad]."""
    jac = np.zeros((1, 2, 3, N_J)) if jacobian is None else jacobian
    return SoleTiltLinearisation(
        joint_names=("a", "b", "c"), q_rad=np.zeros((1, N_J)),
        sole_in_trunk=np.broadcast_to(np.eye(3), (1, 2, 3, 3)).copy(),
        sole_angular_jacobian=jac, planned_up=np.tile([0.0, 0.0, 1.0], (1, 2, 1)),
        on_ground=np.array([ground]), planned_tilt_rad=np.array([planned_tilt], dtype=float))


@pytest.mark.parametrize("axis, index", [((1, 0, 0), 0), ((0, 1, 0), 1)])
def test_a_tilted_trunk_over_a_planned_leg_is_the_soles_tilt(axis, index):
    """The leg as planned: each sole tilts as the IMU does (roll about x, pitch about y:
    toes down positive)."""
    angle = 0.01
    tilt = measured_sole_tilt_rad(_synthetic(), 0, np.zeros(N_J), _quat_wxyz(axis, angle))
    expected = np.zeros(2)
    expected[index] = math.sin(angle)
    np.testing.assert_allclose(tilt, [expected, expected], atol=1e-12)


def test_the_ankle_turning_the_leg_back_leaves_the_sole_flat():
    """IMU rolled +φ, the left ankle's joint turned −φ about the sole's x: the left sole is
    flat (to second order), the right one (no joint) still rolled φ."""
    jac = np.zeros((1, 2, 3, N_J))
    jac[0, 0, 0, 0] = 1.0
    phi = 0.01
    tilt = measured_sole_tilt_rad(_synthetic(jac), 0, np.array([-phi, 0.0, 0.0]),
                                  _quat_wxyz((1, 0, 0), phi))
    assert abs(tilt[0, 0]) < phi ** 2 and abs(tilt[0, 1]) < phi ** 2
    assert tilt[1, 0] == pytest.approx(math.sin(phi))


@pytest.fixture(scope="module")
def step_plan():
    scenario = load_scenario("gaits/acyclic_step.toml")
    return scenario, plan_gait(scenario)


def test_measured_tilt_matches_pinocchios_kinematics(step_plan):
    """At a plan sample, the trunk rotated in the world and the joints moved a little: the
    linearised measurement against the soles' orientation by Pinocchio's forward
    kinematics (to the linearisation's second order)."""
    scenario, plan = step_plan
    model = pin.Model(robot_entry("rh2").pinocchio_model())
    data = model.createData()
    names = tuple(model.names[j] for j in range(2, model.njoints))
    lin = linearise_sole_tilt(plan, "rh2", ("left_sole", "right_sole"), names,
                              (scenario.robot.sole_length_m, scenario.robot.sole_width_m))
    s = plan.n_samples // 2
    rng = np.random.default_rng(1)
    dq = rng.normal(0.0, 2e-3, len(names))
    trunk = pin.exp3(np.array([0.004, -0.006, 0.0]))
    q = np.array(plan.configuration[s], dtype=float)
    base = pin.XYZQUATToSE3(q[:7])
    base.rotation = trunk @ base.rotation
    q[:7] = pin.SE3ToXYZQUAT(base)
    for j, n in enumerate(names):
        q[model.joints[model.getJointId(n)].idx_q] += dq[j]
    pin.framesForwardKinematics(model, data, q)
    quat = pin.Quaternion(base.rotation)
    imu = np.array([quat.w, quat.x, quat.y, quat.z])
    tilt = measured_sole_tilt_rad(lin, s, lin.q_rad[s] + dq, imu)
    for f, frame in enumerate(("left_sole", "right_sole")):
        u = data.oMf[model.getFrameId(frame)].rotation.T[:, 2]
        truth = (u[1] - lin.planned_up[s, f, 1], -(u[0] - lin.planned_up[s, f, 0]))
        np.testing.assert_allclose(tilt[f], truth, atol=5e-5)
        assert np.abs(tilt[f]).max() > 2e-3  # a tilt was there to measure


def _law(lin, gain=0.5, max_offset_rad=0.05):
    return SoleTiltCompensation(lin, (gain, gain), 0.02, max_offset_rad, 0.0024)


def test_the_stance_ankle_follows_the_tilt_the_swing_and_double_support_return():
    lin = _synthetic(ground=(True, False))  # left stance, right swing
    law = _law(lin, gain=0.5)
    imu = _quat_wxyz((1, 0, 0), 0.01)
    for _ in range(200):  # 0.48 s = 24 τ
        law.step(0, np.zeros(N_J), imu, np.array([500.0, 0.0]))
    assert law.offset_rad[0, 0] == pytest.approx(0.5 * math.sin(0.01), rel=1e-6)
    assert np.all(law.offset_rad[1] == 0.0)  # the swing foot: nothing
    # an unloaded stance sole (below the threshold) returns to the plan
    for _ in range(200):
        law.step(0, np.zeros(N_J), imu, np.array([SOLE_TILT_MIN_FORCE_N - 1.0, 0.0]))
    assert abs(law.offset_rad[0, 0]) < 1e-8
    # double support: both soles return to the plan even when loaded
    both = _law(_synthetic(ground=(True, True)), gain=0.5)
    both.offset_rad[:] = 0.01
    for _ in range(200):
        both.step(0, np.zeros(N_J), imu, np.array([300.0, 300.0]))
    assert np.abs(both.offset_rad).max() < 1e-8


def test_limit_and_measure_only():
    lin = _synthetic(ground=(True, False))
    law = _law(lin, gain=1.0, max_offset_rad=1e-3)
    for _ in range(200):
        law.step(0, np.zeros(N_J), _quat_wxyz((0, 1, 0), -0.01), np.array([500.0, 0.0]))
    assert law.offset_rad[0, 1] == pytest.approx(-1e-3)  # −0.01 rad asked: limited
    quiet = _law(lin, gain=1.0)
    quiet.step(0, np.zeros(N_J), _quat_wxyz((1, 0, 0), 0.01), np.array([500.0, 0.0]),
               correct=False)
    assert np.all(quiet.offset_rad == 0.0) and quiet.tilt_rad[0, 0] > 0


def test_in_the_loop_the_stance_sole_tilt_is_compensated(step_plan):
    """The paper's step with the stabilizer, through its single support (t = 1.3–1.8 s):
    with g_roll = 0.5 the ankle offsets reach the reference the errors are measured against,
    and the trunk (MuJoCo's true orientation) rolls less than without."""
    from rh2_sim.walk import WalkConfig, run_walk

    scenario, plan = step_plan
    stop = 1.8
    on = replace(scenario, stabilizer=replace(scenario.stabilizer, sole_roll_gain=0.5))
    without = run_walk(WalkConfig(scenario=scenario, stabilizer=True), plan, stop_s=stop)
    with_tilt = run_walk(WalkConfig(scenario=on, stabilizer=True), plan, stop_s=stop)
    ss = without.time_s >= 1.3

    def roll_rms_rad(r):
        w, x, y, z = r.bodies.body_quaternion_wxyz[:, r.bodies.body_names.index("trunk")].T
        roll = np.arctan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
        return float(np.sqrt(np.mean(roll[ss] ** 2)))

    assert roll_rms_rad(with_tilt) < 0.85 * roll_rms_rad(without)  # 0.75 measured
    ankles = [with_tilt.legs.joint_names.index(n) for n in with_tilt.legs.joint_names
              if "ankle" in n]
    diff = (with_tilt.stabilizer.joint_offset_rad - without.stabilizer.joint_offset_rad)
    assert np.abs(diff[ss][:, ankles]).max() > 1e-4


def test_each_axis_has_its_own_gain():
    """g = (0.5, 0): the roll is compensated, the pitch not."""
    law = SoleTiltCompensation(_synthetic(ground=(True, False)), (0.5, 0.0), 0.02, 0.05,
                               0.0024)
    imu = _quat_wxyz((1, 1, 0) / np.sqrt(2), 0.014)  # rolled and pitched 0.01 rad each
    for _ in range(200):
        law.step(0, np.zeros(N_J), imu, np.array([500.0, 0.0]))
    assert law.tilt_rad[0, 1] == pytest.approx(0.01, rel=0.02)
    assert law.offset_rad[0, 0] == pytest.approx(0.5 * law.tilt_rad[0, 0], rel=1e-6)
    assert law.offset_rad[0, 1] == 0.0


def test_a_soles_tilt_stiffness_is_its_four_corner_springs():
    """K w² and K l², K = m g / (8 sink): four corners at ±l/2, ±w/2 of each of two soles;
    for RH-2 (56 kg, 0.22 × 0.12 m, 0.75 mm sink) about 1318 and 4432 N·m/rad."""
    contact = ContactParams()
    k = 56.0 * STANDARD_GRAVITY_M_S2 / (8 * contact.sink_m)
    roll, pitch = sole_tilt_stiffness_n_m_per_rad(56.0, 0.22, 0.12, contact)
    # a tilt φ about x lifts the corners at ±w/2 by ∓φ w/2: moment 4 K (w/2)² φ
    assert roll == pytest.approx(4 * k * 0.06 ** 2, rel=1e-12)
    assert pitch == pytest.approx(4 * k * 0.11 ** 2, rel=1e-12)
    assert roll == pytest.approx(1318.5, abs=0.5) and pitch == pytest.approx(4431.5, abs=0.5)
    softer = sole_tilt_stiffness_n_m_per_rad(56.0, 0.22, 0.12, ContactParams(sink_m=0.0015))
    assert softer[0] == pytest.approx(roll / 2, rel=1e-12)


def test_the_plans_contact_tilt_is_the_stance_soles_moment_over_its_stiffness(step_plan):
    """The paper's step: in its single support the right (stance) sole's planned tilt is
    −F d_y / k_roll, +F d_x / k_pitch with F = m (g + c̈_z) and d the plan's whole-body ZMP
    (Pinocchio's RNEA of the planned motion) relative to the sole (yaw 0); the swing foot
    and the double supports get none."""
    scenario, plan = step_plan
    lin = linearise_sole_tilt(plan, "rh2", ("left_sole", "right_sole"),
                              tuple(f"{s}_{j}" for s in ("left", "right") for j in (
                                  "hip_yaw", "hip_roll", "hip_pitch", "knee", "ankle_pitch",
                                  "ankle_roll")),
                              (scenario.robot.sole_length_m, scenario.robot.sole_width_m))
    mass = float(pin.computeTotalMass(pin.Model(robot_entry("rh2").pinocchio_model())))
    k_roll, k_pitch = sole_tilt_stiffness_n_m_per_rad(mass, scenario.robot.sole_length_m,
                                                      scenario.robot.sole_width_m)
    single = lin.on_ground.sum(axis=1) == 1
    stance = single & lin.on_ground[:, 1]
    assert stance.sum() > 100 and not (single & lin.on_ground[:, 0]).any()  # right stance
    force = mass * (STANDARD_GRAVITY_M_S2 + plan.com_acceleration_m_per_s2[:, 2])
    model = pin.Model(robot_entry("rh2").pinocchio_model())
    zmp = multibody_zmp_m(model, np.asarray(plan.configuration), np.asarray(
        plan.generalized_velocity), np.asarray(plan.generalized_acceleration))
    d = zmp - plan.right_sole_m[:, :2]
    np.testing.assert_allclose(lin.planned_tilt_rad[stance, 1, 0],
                               -force[stance] * d[stance, 1] / k_roll, rtol=1e-9, atol=1e-15)
    np.testing.assert_allclose(lin.planned_tilt_rad[stance, 1, 1],
                               force[stance] * d[stance, 0] / k_pitch, rtol=1e-9, atol=1e-15)
    assert np.abs(lin.planned_tilt_rad[stance, 1]).max() > 1e-3  # the plan's ZMP is off centre
    assert np.all(lin.planned_tilt_rad[~stance] == 0.0)
    assert np.all(lin.planned_tilt_rad[:, 0] == 0.0)


def test_the_feedforward_follows_the_plans_tilt_without_a_measurement():
    """Feedforward only (measured-tilt gains 0): the stance ankle's correction goes to g_ff
    times the plan's tilt through the lag, whatever the IMU reads; a foot the plan has no
    tilt for returns to zero."""
    lin = _synthetic(ground=(True, False), planned_tilt=((0.004, -0.002), (0.0, 0.0)))
    law = SoleTiltCompensation(lin, (0.0, 0.0), 0.02, 0.05, 0.0024, feedforward_gain=(0.5, 0.25))
    for _ in range(200):  # 24 τ
        law.step(0, np.zeros(N_J), _quat_wxyz((1, 0, 0), 0.03), np.array([500.0, 0.0]))
    np.testing.assert_allclose(law.offset_rad[0], (0.5 * 0.004, 0.25 * -0.002), rtol=1e-6)
    assert np.all(law.offset_rad[1] == 0.0)
    off = SoleTiltCompensation(lin, (0.0, 0.0), 0.02, 0.05, 0.0024)
    off.step(0, np.zeros(N_J), _quat_wxyz((1, 0, 0), 0.03), np.array([500.0, 0.0]))
    assert np.all(off.offset_rad == 0.0)  # the default: no feedforward
