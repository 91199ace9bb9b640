"""The acceptance holds for other noise seeds and for the gait issue's other scenarios."""

from __future__ import annotations

import pytest

from rh2_sim.walk import WalkConfig, run_walk
from rh2_sim.walk.metrics import summarize

ANKLE_KNEE_MAX_DEG = 1.0
FOOT_MAX_M = 0.01


def _walk(shipped_plan, path: str, seed: int | None):
    scenario, plan = shipped_plan(path)  # load_scenario(path), plan_gait of it (conftest)
    return summarize(run_walk(WalkConfig(scenario=scenario, noise_seed=seed), plan))


@pytest.mark.parametrize(("path", "seed"), [
    ("gaits/acyclic_step.toml", 1),
    ("gaits/acyclic_step.toml", 2),
    ("gaits/short_step_right.toml", None),
    ("gaits/high_step_left.toml", None),
])
def test_acceptance_variants(path, seed, shipped_plan):
    s = _walk(shipped_plan, path, seed)
    assert not s["fell"], s["fall"]["message"]
    worst = max(v["max_abs_error_deg"] for k, v in s["joints"].items()
                if "ankle" in k or "knee" in k)
    assert worst < ANKLE_KNEE_MAX_DEG
    assert s["foot"]["max_abs_error_m"]["x"] <= FOOT_MAX_M
    assert s["foot"]["max_abs_error_m"]["z"] <= FOOT_MAX_M
