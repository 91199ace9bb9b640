"""Fixtures: the shipped scenarios planned once per module on a small test biped.

``biped_test.urdf`` (beside this file) has RH-2's names and proportions (thigh 0.33 m,
shank 0.30 m, ankle-to-sole 0.12 m, hip spacing 0.29 m, 56 kg) so the tests stay hermetic;
``tests/robot/test_plan.py`` runs the same checks on every registered robot (RH-2, Talos).
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest

from rh2_sim.planning import HumanoidModel, load_scenario, plan_gait

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[1]
GAITS = REPO / "gaits"
TEST_URDF = HERE / "biped_test.urdf"
RH2_URDF = REPO / "models" / "rh2" / "rh2.urdf"
SCENARIOS = ("acyclic_step", "short_step_right", "high_step_left")


def scenario_on(name: str, urdf: Path):
    scenario = load_scenario(GAITS / f"{name}.toml")
    robot = dataclasses.replace(scenario.robot, urdf_path=urdf)
    return dataclasses.replace(scenario, robot=robot)


@pytest.fixture(scope="module", params=SCENARIOS)
def planned(request):
    """(scenario, robot model, plan) of each shipped scenario on the test biped."""
    scenario = scenario_on(request.param, TEST_URDF)
    robot = HumanoidModel(scenario.robot)
    return scenario, robot, plan_gait(scenario, robot)
