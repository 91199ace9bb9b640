"""Step adjustment (capture-point stepping, issue 13; :mod:`rh2_sim.balance.step_adjustment`):
the law and the feet's corrections over a swing and the double support after it, on
synthetic inputs (no walk: the pushed walks are ``scripts/push_recovery.py``'s)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rh2_sim.balance.heading import heading_feedback_runs
from rh2_sim.balance.step_adjustment import StepAdjustment, step_adjustment_m
from rh2_sim.errors import ParameterError
from rh2_sim.params.stabilizer import StabilizerParams
from rh2_sim.planning import Footstep, gait_from_footsteps
from tests.balance.test_heading import DT_S, two_leg_linearisation

ON = StabilizerParams(step_adjustment_gain=1.0, step_adjustment_threshold_m=0.01,
                      max_step_adjustment_m=0.05)


def _run(adjust: StepAdjustment, t0_s: float, t1_s: float, dcm=lambda t: np.zeros(2),
         force_n=lambda t: np.zeros(2)) -> None:
    for t in np.arange(t0_s, t1_s, DT_S):
        adjust.step(0, dcm(t), float(t), force_n(t))


def test_the_law_is_the_dcm_error_beyond_the_threshold_clipped():
    assert step_adjustment_m(np.array([0.03, -0.004]), 1.0, 0.01, 0.05) == pytest.approx(
        [0.02, 0.0])
    assert step_adjustment_m(np.array([-0.03, 0.2]), 0.5, 0.01, 0.05) == pytest.approx(
        [-0.01, 0.05])


def test_a_forward_dcm_error_moves_the_swing_foot_by_it_and_the_trunk_follows():
    """The DCM runs 35 mm ahead during the left swing: the left foot lands 25 mm further
    (35 − 10 threshold), the right (stance) foot is not moved; in the double support both
    move back by 25 mm together (their relative pose kept): the trunk ends over the landed
    foot, whose adjustment is then zero; the right foot's next swing brings it to zero
    (its planned place relative to the trunk, i.e. 25 mm ahead with the walk)."""
    adjust = StepAdjustment(two_leg_linearisation(), ON)
    _run(adjust, 0.0, 1.0, dcm=lambda t: np.array([0.035, 0.0]))  # standing: nothing
    assert np.all(adjust.adjustment_m == 0.0)
    _run(adjust, 1.0, 1.5, dcm=lambda t: np.array([0.035, 0.0]))
    assert adjust.adjustment_m[0] == pytest.approx([0.025, 0.0], abs=1e-6)
    assert np.all(adjust.adjustment_m[1] == 0.0)
    offset, _ = adjust.joint_offsets(0)
    assert offset[0] == pytest.approx(0.025, abs=1e-6) and offset[6] == 0.0
    _run(adjust, 1.5, 1.7)  # half the double support: the relative pose kept
    relative = adjust.adjustment_m[0] - adjust.adjustment_m[1]
    assert relative == pytest.approx(adjust.landings[0], abs=1e-12)
    assert 0.0 < adjust.adjustment_m[0, 0] < 0.025
    _run(adjust, 1.7, 1.9)
    assert adjust.adjustment_m[0] == pytest.approx([0.0, 0.0], abs=1e-6)
    assert adjust.adjustment_m[1] == pytest.approx([-0.025, 0.0], abs=1e-6)
    _run(adjust, 1.9, 2.4)  # the right swing, no DCM error: to its planned place
    assert adjust.adjustment_m == pytest.approx(np.zeros((2, 2)), abs=1e-6)
    assert adjust.landings[0] == pytest.approx([0.025, 0.0], abs=1e-6)


def test_sideways_only_with_the_lateral_gain():
    """By default the foothold moves forward/backward only; k_y moves it sideways."""
    adjust = StepAdjustment(two_leg_linearisation(), ON)
    _run(adjust, 1.0, 1.5, dcm=lambda t: np.array([0.03, -0.04]))
    assert adjust.adjustment_m[0] == pytest.approx([0.02, 0.0], abs=1e-6)
    lateral = StepAdjustment(two_leg_linearisation(), StabilizerParams(
        step_adjustment_gain=1.0, step_adjustment_lateral_gain=0.5))
    _run(lateral, 1.0, 1.5, dcm=lambda t: np.array([0.03, -0.04]))
    assert lateral.adjustment_m[0] == pytest.approx([0.02, -0.015], abs=1e-6)


def test_a_dcm_error_within_the_threshold_moves_nothing():
    adjust = StepAdjustment(two_leg_linearisation(), ON)
    _run(adjust, 0.9, 2.5, dcm=lambda t: np.array([0.009, -0.009]))
    assert np.all(adjust.adjustment_m == 0.0)


def test_the_target_is_frozen_in_the_last_fifth_and_an_early_contact_holds_it():
    adjust = StepAdjustment(two_leg_linearisation(), ON)
    _run(adjust, 1.0, 1.405, dcm=lambda t: np.array([0.03, 0.0]))  # to τ = 0.81
    _run(adjust, 1.405, 1.5, dcm=lambda t: np.array([0.20, 0.0]))  # too late to count
    assert adjust.adjustment_m[0] == pytest.approx([0.02, 0.0], abs=1e-6)
    early = StepAdjustment(two_leg_linearisation(), ON)
    _run(early, 1.0, 1.44, dcm=lambda t: np.array([0.03, 0.0]))  # τ = 0.88
    held = early.adjustment_m.copy()
    _run(early, 1.44, 1.5, dcm=lambda t: np.array([0.03, 0.0]),
         force_n=lambda t: np.array([300.0, 300.0]))
    assert np.array_equal(early.adjustment_m, held)
    assert 0.0 < held[0, 0] < 0.02


def test_the_adjustment_is_in_the_trunk_axes():
    """A trunk heading of 90°: a DCM error along world +y is the trunk's +x."""
    adjust = StepAdjustment(two_leg_linearisation(math.pi / 2), ON)
    _run(adjust, 1.0, 1.5, dcm=lambda t: np.array([0.0, 0.03]))
    assert adjust.adjustment_m[0] == pytest.approx([0.02, 0.0], abs=1e-6)
    # and back in world axes for the estimator: the left foot carries everything
    assert adjust.estimate_shift_m(0, np.array([100.0, 0.0])) == pytest.approx(
        np.array([[0.0, 0.02]]), abs=1e-6)


def test_the_estimate_shift_is_force_weighted():
    adjust = StepAdjustment(two_leg_linearisation(), ON)
    adjust.adjustment_m[:] = [[0.02, 0.0], [0.0, -0.01]]
    assert adjust.estimate_shift_m(0, np.array([300.0, 100.0])) == pytest.approx(
        np.array([[0.015, -0.0025]]))
    assert adjust.estimate_shift_m(0, np.zeros(2)) == pytest.approx(np.array([[0.01, -0.005]]))


def test_the_step_adjustment_brings_the_landing_consistency_with_it():
    soles = {"left": np.array([0.0, 0.145, 0.0]), "right": np.array([0.0, -0.145, 0.0])}
    steps = tuple(Footstep(foot, tuple(soles[foot] + [0.1 * (k + 1), 0.0, 0.0]),
                           0.7 + 0.9 * k, 0.5, 0.04) for k, foot in enumerate(("left", "right")))
    straight = gait_from_footsteps(soles, steps, 0.3, 2.5, 2.8)
    assert not heading_feedback_runs(StabilizerParams(), straight)
    assert heading_feedback_runs(ON, straight)
    with pytest.raises(ParameterError, match="stabilizer.step_adjustment_gain = 1.0"):
        StabilizerParams(step_adjustment_gain=1.0, heading_feedback="off")


@pytest.mark.parametrize("key, value", [("step_adjustment_gain", -0.1),
                                        ("step_adjustment_gain", 4.0),
                                        ("step_adjustment_lateral_gain", -1.0),
                                        ("step_adjustment_threshold_m", float("nan")),
                                        ("max_step_adjustment_m", 0.5)])
def test_the_step_adjustment_keys_are_checked(key, value):
    with pytest.raises(ParameterError, match=f"stabilizer.{key}"):
        StabilizerParams(**{key: value})
