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
from tests.walk.issue13_targets import assert_walk_targets


def test_turn_left_turns_90_degrees_without_a_fall():
    scenario = load_scenario("gaits/turn_left.toml")
    s = summarize(run_walk(WalkConfig(scenario=scenario), plan_gait(scenario)))
    assert s["stabilizer"]["enabled"] and s["stabilizer"]["heading_feedback"]
    assert_walk_targets(s, scenario.walk.steps)
    assert abs(s["base"]["final_yaw_deg"] - 90.0) < 1.0
