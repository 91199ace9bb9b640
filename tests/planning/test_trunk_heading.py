"""The trunk's planned heading (issue 13, turn_left): a turn's heading change spread over
the step cycle, from mid double support to mid double support
(:meth:`rh2_sim.planning.ContactSchedule.trunk_yaws`). No planning: the schedule only."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rh2_sim.planning import ContactSchedule, Footstep, gait_from_footsteps

SOLES = {"left": np.array([0.0, 0.145, 0.0]), "right": np.array([0.0, -0.145, 0.0])}
TURN_RAD = math.radians(15.0)


def _schedule(turn_rad: float) -> ContactSchedule:
    """Four footsteps of 0.5 s swings, 0.4 s double supports, each turning the walking
    frame by ``turn_rad`` (a turn_left in miniature; 0: straight)."""
    steps = tuple(Footstep(foot, tuple(SOLES[foot] + [0.1 * (k + 1), 0.0, 0.0]),
                           0.7 + 0.9 * k, 0.5, 0.04, yaw_rad=turn_rad * (k + 1))
                  for k, foot in enumerate(("left", "right", "left", "right")))
    return ContactSchedule(gait_from_footsteps(SOLES, steps, 0.3, 4.3, 4.6), 0.22, 0.12)


def _midway(schedule: ContactSchedule, t: np.ndarray):
    yaws = schedule.sole_yaws(t)
    return tuple(0.5 * (a + b) for a, b in zip(yaws["left"], yaws["right"], strict=True))


def test_a_straight_gait_keeps_the_midway_heading_exactly():
    schedule = _schedule(0.0)
    t = np.arange(0.0, 4.6, 0.001)
    for new, old in zip(schedule.trunk_yaws(t), _midway(schedule, t), strict=True):
        assert np.array_equal(new, old)


def test_a_turn_is_spread_over_the_step_cycle():
    schedule = _schedule(TURN_RAD)
    dt = 1e-4
    t = np.arange(0.0, 4.6, dt)
    yaw, rate, acc = schedule.trunk_yaws(t)
    mid_yaw, _, mid_acc = _midway(schedule, t)
    # midway between the soles at every double support's middle (both feet at rest)
    for phase in schedule.gait.phases:
        if phase.kind == "double_support":
            k = int(round(0.5 * (phase.start_s + phase.stop_s) / dt))
            assert yaw[k] == pytest.approx(mid_yaw[k], abs=1e-9)
            assert rate[k] == pytest.approx(0.0, abs=1e-6)
    # the same total turn, rate and acceleration consistent with the heading
    assert yaw[-1] == pytest.approx(mid_yaw[-1], abs=1e-12)
    assert np.allclose(np.gradient(yaw, dt), rate, atol=2e-3)
    assert np.allclose(np.gradient(rate, dt), acc, atol=2e-2)
    # 0.9 s from knot to knot instead of the 0.5 s swing: (0.5/0.9)^2 of the acceleration
    assert np.abs(acc).max() <= 0.32 * np.abs(mid_acc).max()
    assert np.abs(acc).max() == pytest.approx(5.7735 * TURN_RAD / 0.9**2, rel=1e-3)
