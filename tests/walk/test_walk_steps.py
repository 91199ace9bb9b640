"""RH-2 walks walk_forward (0.15 m, 0.5 s swings): three steps with its references replayed
(no stabilizer), and the whole 10-step walk with the balance stabilizer (issue 13's CI
test): no fall, sub-degree tracking, every landing on its foothold.

Planned for the cart-table ZMP alone (before issue 13's whole-body pass) the same walk was
flagged at t = 2.7456 s: the swing leg's momentum rolled the stance foot on the soft
contact and the next foot had not landed at its touchdown (docs/walking.md). Replayed, the
10-step walk is flagged after 7 steps (the footholds drift without feedback); with the
stabilizer it walks to the end."""

from __future__ import annotations

from dataclasses import replace

from rh2_sim.planning import load_scenario, plan_gait
from rh2_sim.walk import WalkConfig, run_walk
from rh2_sim.walk.metrics import summarize
from tests.walk.issue13_targets import (
    ANKLE_MAX_DEG,
    JOINT_MAX_DEG,
    LANDING_MAX_M,
    assert_walk_targets,
)

STEPS = 3


def test_three_steps_of_walk_forward_walk_without_a_stabilizer():
    scenario = load_scenario("gaits/walk_forward.toml")
    scenario = replace(scenario, walk=replace(scenario.walk, steps=STEPS))
    plan = plan_gait(scenario)
    assert plan.metadata["com_whole_body_zmp_passes"] >= 1
    s = summarize(run_walk(WalkConfig(scenario=scenario, stabilizer=False), plan))
    assert not s["stabilizer"]["enabled"]
    assert not s["fell"] and not s["diverged"], s["fall"]["message"]
    errors = {name: m["max_abs_error_deg"] for name, m in s["joints"].items()}
    assert max(errors.values()) < JOINT_MAX_DEG, errors
    assert max(e for name, e in errors.items() if "ankle" in name) < ANKLE_MAX_DEG, errors
    assert len(s["steps"]) == STEPS
    for row in s["steps"]:
        assert row["landing_error_m"] < LANDING_MAX_M and not row["after_fall"], row


def test_the_ten_steps_of_walk_forward_walk_with_the_stabilizer():
    """Issue 13's targets for walk_forward (i-PID, default seed, no disturbance)."""
    scenario = load_scenario("gaits/walk_forward.toml")
    assert scenario.walk.steps >= 10
    s = summarize(run_walk(WalkConfig(scenario=scenario)))
    assert s["stabilizer"]["enabled"]  # on by default for a walk
    # the sole roll feedforward (gaits/walk_forward.toml) is reported as its own correction
    assert s["stabilizer"]["corrections"]["sole_tilt_offset_deg"]["max"] > 0.1
    assert_walk_targets(s, scenario.walk.steps)
