"""RH-2 turns 90° (gaits/turn_left.toml) with the balance stabilizer: issue 13's targets
(i-PID, default seed, no disturbance). Before the heading feedback and landing consistency
(rh2_sim/balance/heading.py) this walk met every target but was flagged fallen at
t = 4.6416 s: a 5.38 mm stance slip at footstep 3's landing, where the two loaded soles
were squeezed and twisted against each other through the floor (docs/walking.md,
"Turning")."""

from __future__ import annotations

from rh2_sim.planning import load_scenario, plan_gait
from rh2_sim.walk import WalkConfig, run_walk
from rh2_sim.walk.metrics import summarize

ANKLE_MAX_DEG = 0.3  # issue 13's targets
JOINT_MAX_DEG = 0.5
LANDING_MAX_M = 0.01
LANDING_MAX_DEG = 1.0
ZMP_INSIDE_MIN = 0.95


def test_turn_left_turns_90_degrees_without_a_fall():
    scenario = load_scenario("gaits/turn_left.toml")
    s = summarize(run_walk(WalkConfig(scenario=scenario), plan_gait(scenario)))
    assert s["stabilizer"]["enabled"] and s["stabilizer"]["heading_feedback"]
    assert not s["fell"] and not s["diverged"], s["fall"]["message"]
    errors = {name: m["max_abs_error_deg"] for name, m in s["joints"].items()}
    assert max(errors.values()) < JOINT_MAX_DEG, errors
    assert max(e for name, e in errors.items() if "ankle" in name) < ANKLE_MAX_DEG, errors
    assert len(s["steps"]) == scenario.walk.steps
    for row in s["steps"]:
        assert row["landing_error_m"] < LANDING_MAX_M, row
        assert abs(row["landing_yaw_error_deg"]) < LANDING_MAX_DEG, row
    assert s["zmp"]["single_support_inside_fraction"] >= ZMP_INSIDE_MIN
    assert abs(s["base"]["final_yaw_deg"] - 90.0) < 1.0
