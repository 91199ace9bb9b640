"""Issue 13's walking targets (i-PID, default seed, no disturbance) as one check of a walk's
``summary.json`` content, shared by the walk tests."""

from __future__ import annotations

ANKLE_MAX_DEG = 0.3
JOINT_MAX_DEG = 0.5
LANDING_MAX_M = 0.01
LANDING_MAX_DEG = 1.0
ZMP_INSIDE_MIN = 0.95


def assert_walk_targets(summary: dict, n_steps: int) -> None:
    """No fall; every joint's max |error| < 0.5°, ankles < 0.3°; ``n_steps`` landings, each
    within 1 cm and 1° of its foothold; the measured ZMP inside the stance sole ≥ 95 % of
    single support."""
    s = summary
    assert not s["fell"] and not s["diverged"], s["fall"]["message"]
    errors = {name: m["max_abs_error_deg"] for name, m in s["joints"].items()}
    assert max(errors.values()) < JOINT_MAX_DEG, errors
    assert max(e for name, e in errors.items() if "ankle" in name) < ANKLE_MAX_DEG, errors
    assert len(s["steps"]) == n_steps
    for row in s["steps"]:
        assert row["landing_error_m"] < LANDING_MAX_M, row
        assert abs(row["landing_yaw_error_deg"]) < LANDING_MAX_DEG, row
    assert s["zmp"]["single_support_inside_fraction"] >= ZMP_INSIDE_MIN
