"""RH-2 walks three steps of walk_forward (0.15 m, 0.5 s swings) with its references
replayed (no stabilizer): no fall, sub-degree tracking, every landing on its foothold.

Planned for the cart-table ZMP alone (before issue 13's whole-body pass) the same walk was
flagged at t = 2.7456 s: the swing leg's momentum rolled the stance foot on the soft
contact and the next foot had not landed at its touchdown (docs/walking.md). About 35 s
on a loaded 2-core machine (two QP passes and 3.7 s of simulation); the 10-step walk is
still flagged after 7 steps and is measured in docs/walking.md, not here."""

from __future__ import annotations

from dataclasses import replace

from rh2_sim.planning import load_scenario, plan_gait
from rh2_sim.walk import WalkConfig, run_walk
from rh2_sim.walk.metrics import summarize

STEPS = 3
ANKLE_MAX_DEG = 0.3  # issue 13's targets
JOINT_MAX_DEG = 0.5
LANDING_MAX_M = 0.01


def test_three_steps_of_walk_forward_walk_without_a_stabilizer():
    scenario = load_scenario("gaits/walk_forward.toml")
    scenario = replace(scenario, walk=replace(scenario.walk, steps=STEPS))
    plan = plan_gait(scenario)
    assert plan.metadata["com_whole_body_zmp_passes"] >= 1
    s = summarize(run_walk(WalkConfig(scenario=scenario), plan))
    assert not s["fell"] and not s["diverged"], s["fall"]["message"]
    errors = {name: m["max_abs_error_deg"] for name, m in s["joints"].items()}
    assert max(errors.values()) < JOINT_MAX_DEG, errors
    assert max(e for name, e in errors.items() if "ankle" in name) < ANKLE_MAX_DEG, errors
    assert len(s["steps"]) == STEPS
    for row in s["steps"]:
        assert row["landing_error_m"] < LANDING_MAX_M and not row["after_fall"], row
