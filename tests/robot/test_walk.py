"""The closed-loop step on every registered robot (its ``walk_gait``, e.g.
``gaits/talos_step.toml``): the walk picks the legs, actuators and gains of the robot the
scenario names, and the i-PID tracks the step."""

from __future__ import annotations

import pytest

from rh2_sim.walk import WalkConfig, run_walk
from rh2_sim.walk.metrics import summarize

JOINT_ERROR_TOL_DEG = {"rh2": 0.3, "talos": 0.3}
"""Worst joint error of the maneuver (measured RH-2 0.171°, Talos 0.195°, docs/talos.md)."""
FOOT_ERROR_TOL_M = 0.005
MASS_TOL_KG = 1e-6


@pytest.fixture(scope="module")
def walk(robot, walk_gait_plan, request):
    scenario, plan = walk_gait_plan(robot.name)  # walk_scenario(robot.name) and its plan
    config = WalkConfig(scenario=scenario)
    if robot.name == "rh2":  # RH-2's is the default walk: the session's one (conftest)
        result = request.getfixturevalue("default_walk_result")
        assert result.config == config
    else:
        result = run_walk(config, plan)
    return robot, config, result, summarize(result)


def test_walk_selects_the_named_robot(walk):
    robot, config, result, _ = walk
    assert config.scenario.robot.name == robot.name
    assert config.robot == robot.name
    assert config.gains_path == robot.gains_path
    assert result.legs.joint_names == robot.joint_names
    mass = float(result.legs.model.body_mass.sum())
    assert mass == pytest.approx(robot.description().total_mass_kg, abs=MASS_TOL_KG)


def test_ipid_tracks_the_step(walk):
    robot, _, result, summary = walk
    assert not result.diverged
    assert not summary["fell"], summary["fall"]["message"]
    worst = max(m["max_abs_error_deg"] for m in summary["joints"].values())
    assert worst < JOINT_ERROR_TOL_DEG[robot.name]
    assert max(summary["foot"]["max_abs_error_m"].values()) < FOOT_ERROR_TOL_M
    assert all(m["current_saturated_fraction"] == 0.0 for m in summary["joints"].values())
