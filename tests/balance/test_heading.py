"""Heading feedback and landing consistency of a turning walk (issue 13, turn_left;
:mod:`rh2_sim.balance.heading`): the mechanism on synthetic inputs, the linearisation on a
real plan. No walk is simulated here (the whole turn: ``scripts/turn_check.py``)."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest

from rh2_sim.balance.heading import (
    HeadingFeedback,
    HeadingLinearisation,
    heading_feedback_runs,
    heading_of_wxyz_rad,
    linearise_heading,
    plan_turns,
)
from rh2_sim.errors import ParameterError
from rh2_sim.params.stabilizer import StabilizerParams
from rh2_sim.planning import Footstep, gait_from_footsteps, scenario_from_dict

SOLES = {"left": np.array([0.0, 0.145, 0.0]), "right": np.array([0.0, -0.145, 0.0])}
DT_S = 0.0024
N_JOINT = 12
SWINGS = ((0, 1.0, 1.5), (1, 1.9, 2.4))
"""Left swings 1.0-1.5 s, right 1.9-2.4 s (plan time)."""


def _gait(yaw_rad: float):
    steps = tuple(Footstep(foot, tuple(SOLES[foot] + [0.1 * (k + 1), 0.0, 0.0]),
                           0.7 + 0.9 * k, 0.5, 0.04, yaw_rad=yaw_rad * (k + 1))
                  for k, foot in enumerate(("left", "right")))
    return gait_from_footsteps(SOLES, steps, 0.3, 2.5, 2.8)


def test_only_a_turning_gait_gets_heading_feedback():
    assert not plan_turns(_gait(0.0))
    assert plan_turns(_gait(math.radians(15.0)))


def test_the_switch_decides_which_walks_get_it():
    straight, turning = _gait(0.0), _gait(math.radians(15.0))
    default = StabilizerParams()
    assert not heading_feedback_runs(default, straight)
    assert heading_feedback_runs(default, turning)
    always = scenario_from_dict({"stabilizer": {"heading_feedback": "always"}}).stabilizer
    assert heading_feedback_runs(always, straight)
    off = StabilizerParams(heading_feedback="off")
    assert not heading_feedback_runs(off, turning)
    with pytest.raises(ParameterError, match="stabilizer.heading_feedback = 'sometimes'"):
        StabilizerParams(heading_feedback="sometimes")
    assert "heading_feedback" not in default.gains()


def test_heading_of_a_quaternion():
    half = 0.5 * 0.7
    assert heading_of_wxyz_rad(np.array([math.cos(half), 0.0, 0.0, math.sin(half)])) \
        == pytest.approx(0.7, abs=1e-12)


def two_leg_linearisation(trunk_yaw_rad: float = 0.0) -> HeadingLinearisation:
    """Two 'legs' whose first three joints move their sole by (x, y, yaw) one for one."""
    jac = np.zeros((1, 2, 3, N_JOINT))
    jac[0, 0, :, 0:3] = np.eye(3)
    jac[0, 1, :, 6:9] = np.eye(3)
    return HeadingLinearisation(tuple(f"j{i}" for i in range(N_JOINT)),
                                np.array([trunk_yaw_rad]), jac.copy(), jac, SWINGS)


def _run(feedback: HeadingFeedback, t0_s: float, t1_s: float, imu_yaw_rad: float,
         joint_error=lambda c: np.zeros(N_JOINT), force_n=lambda t: np.zeros(2)) -> None:
    for t in np.arange(t0_s, t1_s, DT_S):
        feedback.step(0, imu_yaw_rad, float(t), joint_error(feedback.correction),
                      force_n(t))


def test_the_swing_foot_lands_at_its_planned_world_yaw_when_the_trunk_has_turned():
    """The trunk heads 0.01 rad left of the plan (IMU): the left foot, swinging, turns by
    −0.01 rad relative to the trunk by its touchdown (world yaw as planned); the right foot,
    on the ground, is not moved; after touchdown the correction is held."""
    fb = HeadingFeedback(two_leg_linearisation(), DT_S)
    _run(fb, 0.0, 1.0, 0.01)  # standing: filtered, nothing moves
    assert fb.error_rad == pytest.approx(0.01, rel=0.01)
    assert np.all(fb.correction == 0.0)
    _run(fb, 1.0, 1.5, 0.01)
    assert fb.correction[0] == pytest.approx([0.0, 0.0, -0.01], abs=2e-5)
    assert np.all(fb.correction[1] == 0.0)
    held = fb.correction.copy()
    _run(fb, 1.5, 1.9, -0.05)  # on the ground: a new heading error moves nothing
    assert np.array_equal(fb.correction, held)
    offset, rate = fb.joint_offsets(0)
    assert offset[2] == pytest.approx(-0.01, abs=2e-5) and np.all(rate == 0.0)


def test_before_the_plan_nothing_is_corrected():
    fb = HeadingFeedback(two_leg_linearisation(), DT_S)
    for t in np.arange(1.0, 1.5, DT_S):
        fb.step(0, 0.01, float(t), np.zeros(N_JOINT), np.zeros(2), correct=False)
    assert np.all(fb.correction == 0.0)


def test_a_landing_mismatch_is_absorbed_by_the_landing_foot():
    """The left foot landed 3 mm forward and 0.005 rad turned from where its reference
    puts it (relative to the right sole): within the absorption window the left reference
    moves there (time constant 0.03 s), the right one does not, then both are held."""
    params = StabilizerParams()
    fb = HeadingFeedback(two_leg_linearisation(), DT_S, params)
    landed = np.array([0.003, 0.0, 0.005])

    def error(correction):  # encoders − reference of each sole, left leg's joints 0..2
        e = np.zeros(N_JOINT)
        e[0:3] = landed - correction[0]
        return e

    _run(fb, 1.0, 1.5, 0.0)
    assert np.all(fb.correction == 0.0)
    _run(fb, 1.5, 1.5 + params.landing_absorb_window_s, 0.0, error)
    left = fb.correction[0]
    assert left == pytest.approx(landed, rel=0.01)
    assert np.all(fb.correction[1] == 0.0)
    after = fb.correction.copy()
    _run(fb, 1.5 + params.landing_absorb_window_s + DT_S, 1.9, 0.0, error)
    assert np.array_equal(fb.correction, after)


def test_an_early_touchdown_starts_the_absorption():
    """Measured contact (F/T above the threshold) in the last fifth of the swing ends the
    swing's interpolation at once: the correction then follows the mismatch only."""
    fb = HeadingFeedback(two_leg_linearisation(), DT_S)
    _run(fb, 0.0, 1.0, 0.01)
    _run(fb, 1.0, 1.42, 0.01)  # τ = 0.84
    before = fb.correction.copy()
    _run(fb, 1.42, 1.5, 0.01, force_n=lambda t: np.array([200.0, 500.0]))
    assert np.array_equal(fb.correction, before)  # no mismatch: held where contact came
    assert before[0, 2] > -0.01 + 1e-4  # short of the full swing's correction


def test_a_heading_gain_of_zero_leaves_the_swing_foot_on_the_plan():
    fb = HeadingFeedback(two_leg_linearisation(), DT_S, StabilizerParams(heading_gain=0.0))
    _run(fb, 0.0, 1.5, 0.01)
    assert np.all(fb.correction == 0.0)


def test_without_an_absorption_window_a_landing_mismatch_stays_in_the_legs():
    fb = HeadingFeedback(two_leg_linearisation(), DT_S,
                         StabilizerParams(landing_absorb_window_s=0.0))
    error = np.zeros(N_JOINT)
    error[0] = 0.003
    _run(fb, 1.0, 1.9, 0.0, lambda c: error)
    assert np.all(fb.correction == 0.0)


@pytest.mark.parametrize("key, value", [("heading_gain", 1.5), ("heading_cutoff_hz", 0.0),
                                        ("landing_absorb_time_s", 0.0),
                                        ("landing_absorb_window_s", float("nan")),
                                        ("landing_contact_force_n", -1.0)])
def test_the_new_stabilizer_keys_are_checked(key, value):
    with pytest.raises(ParameterError, match=f"stabilizer.{key}"):
        StabilizerParams(**{key: value})


def test_the_linearisation_moves_each_sole_as_asked(two_step_plan):
    """On a real plan (turned footsteps need no planning for this: the kinematics are the
    plan's): J_sole · correction = I (x, y, yaw) per foot, the other leg untouched."""
    scenario, plan = two_step_plan
    some = SimpleNamespace(configuration=plan.configuration[::200], gait=plan.gait,
                           n_samples=plan.configuration[::200].shape[0])
    names = scenario.robot.joint_names
    lin = linearise_heading(some, scenario.robot.name,
                            (scenario.robot.left_sole_frame, scenario.robot.right_sole_frame),
                            names)
    n_s = some.configuration.shape[0]
    assert lin.sole_correction.shape == (n_s, 2, 3, len(names))
    for s in range(n_s):
        for f, side in enumerate(("left", "right")):
            product = lin.sole_jacobian[s, f] @ lin.sole_correction[s, f].T
            assert product == pytest.approx(np.eye(3), abs=1e-9)
            other = [j for j, n in enumerate(names) if not n.startswith(side + "_")]
            assert np.all(lin.sole_correction[s, f][:, other] == 0.0)
    quat = some.configuration[:, 3:7]
    assert lin.trunk_yaw_rad == pytest.approx(2.0 * np.arctan2(quat[:, 2], quat[:, 3]),
                                              abs=1e-12)
    assert [f for f, _, _ in lin.swings_s] == [0, 1]


def test_the_offset_and_its_rate_are_each_the_product_of_their_own_correction():
    """joint_offsets (and joint_offset_rad, its first) is each correction's own
    contraction Σ_f,a c_fa g_faj, bit for bit."""
    rng = np.random.default_rng(5)
    g = rng.normal(size=(3, 2, 3, N_JOINT))
    lin = HeadingLinearisation(tuple(f"j{i}" for i in range(N_JOINT)), np.zeros(3), g, g,
                               SWINGS)
    fb = HeadingFeedback(lin, DT_S)
    for sample in range(3):
        fb.correction[:] = rng.normal(size=(2, 3)) * 10.0 ** rng.integers(-6, 1, (2, 3))
        fb.correction_rate[:] = rng.normal(size=(2, 3))
        offset, rate = fb.joint_offsets(sample)
        np.testing.assert_array_equal(offset, np.einsum("fa,faj->j", fb.correction, g[sample]))
        np.testing.assert_array_equal(rate, np.einsum("fa,faj->j", fb.correction_rate,
                                                      g[sample]))
        np.testing.assert_array_equal(fb.joint_offset_rad(sample), offset)
        np.testing.assert_allclose(offset, (fb.correction[..., None] * g[sample]).sum((0, 1)))
