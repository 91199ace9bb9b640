"""A walk of a gait other than the scenario's step: two footsteps on RH-2 (left, then
right, each 0.10 m forward). The walk simulates the plan's whole gait and its windows,
contacts and metrics follow the plan's phases, not the scenario's ``[step]``."""

from __future__ import annotations

import pytest

from rh2_sim.walk import WalkConfig, run_walk
from rh2_sim.walk.metrics import summarize

ADVANCE_M = 0.10
ANKLE_KNEE_MAX_DEG = 1.0
FOOT_MAX_M = 0.01


@pytest.fixture(scope="module")
def two_steps(two_step_plan):
    scenario, plan = two_step_plan  # tests/conftest.py: 2 steps, ADVANCE_M forward each
    result = run_walk(WalkConfig(scenario=scenario), plan)
    return result, summarize(result)


def test_the_walk_covers_the_plans_gait_not_the_scenarios_timing(two_steps):
    result, s = two_steps
    gait = result.plan.gait
    assert gait.duration_s > result.config.scenario.timing.duration_s
    assert result.time_s[-1] >= result.config.settle_s + gait.duration_s - 1e-9
    assert list(s["phases"]) == ["settle", "pre_roll", "maneuver", "final_double_support",
                                 "post_roll"]
    assert s["maneuver_window_s"] == pytest.approx([0.9, 0.6 + 2.1])


def test_two_steps_walk_without_falling(two_steps):
    result, s = two_steps
    assert not s["fell"] and not s["diverged"], s["fall"]["message"]
    for side in ("left", "right"):
        sole = result.bodies.sole_m(side)
        assert sole[-1, 0] - sole[0, 0] == pytest.approx(ADVANCE_M, abs=FOOT_MAX_M)
        for joint in ("knee", "ankle_pitch", "ankle_roll"):
            assert s["joints"][f"{side}_{joint}"]["max_abs_error_deg"] < ANKLE_KNEE_MAX_DEG
    assert s["foot"]["side"] == "left"


def test_every_footstep_is_measured_and_reported(two_steps, capsys):
    from rh2_sim.walk.report import print_walk

    result, s = two_steps
    gait = result.plan.gait
    assert [r["foot"] for r in s["steps"]] == ["left", "right"]
    for row, step in zip(s["steps"], gait.footsteps, strict=True):
        assert row["touchdown_s"] == pytest.approx(result.config.settle_s + step.touchdown_s)
        assert row["planned_position_m"] == pytest.approx(list(step.position_m[:2]))
        assert row["landing_error_m"] < FOOT_MAX_M
        assert abs(row["landing_yaw_error_deg"]) < 1.0
    print_walk(s)
    out = capsys.readouterr().out
    assert "Footsteps" in out and out.count("not measured") == 0


def test_landings_measured_after_a_fall_are_flagged(two_steps, capsys):
    """A landing measured (touchdown + LANDING_SETTLE_S) at or after the fall time is marked
    ``after_fall`` in the summary and in the console table; earlier ones and every landing
    of a walk that did not fall are not."""
    from rh2_sim.walk.falls import FallCriteria
    from rh2_sim.walk.landings import LANDING_SETTLE_S, step_landings
    from rh2_sim.walk.report import print_walk

    result, s = two_steps
    assert [r["after_fall"] for r in s["steps"]] == [False, False]  # it did not fall
    measured = [r["touchdown_s"] + LANDING_SETTLE_S for r in s["steps"]]
    between = 0.5 * (measured[0] + measured[1])
    assert [r["after_fall"] for r in step_landings(result, between)] == [False, True]
    assert [r["after_fall"] for r in step_landings(result, measured[0])] == [True, True]
    # a detector that calls any stance motion a fall: it "falls" in the first stance
    fallen = summarize(result, FallCriteria(max_stance_slip_m=1e-9))
    assert fallen["fell"] and fallen["fall"]["time_s"] < measured[0]
    assert [r["after_fall"] for r in fallen["steps"]] == [True, True]
    print_walk(fallen)
    out = capsys.readouterr().out
    assert "after fall" in out and out.count("yes") == 2
    print_walk(s)
    assert "after fall" not in capsys.readouterr().out
