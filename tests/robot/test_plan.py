"""The paper's acyclic step planned on every registered robot (its ``walk_gait``:
``gaits/acyclic_step.toml``, ``gaits/talos_step.toml``) passes the planner's checks (the
same ones as on the test biped)."""

from __future__ import annotations

from rh2_sim.planning import HumanoidModel
from rh2_sim.planning.robot_gaits import walk_scenario
from tests.planning import plan_checks


def test_walk_gait_passes_the_planner_checks(robot, walk_gait_plan):
    scenario, plan = walk_gait_plan(robot.name)  # plan_gait(scenario), shared
    assert scenario == walk_scenario(robot.name)
    assert scenario.robot.name == robot.name
    assert scenario.robot.urdf_path.resolve() == robot.urdf_path
    humanoid = HumanoidModel(scenario.robot)
    plan_checks.check_forward_kinematics(scenario, humanoid, plan)
    plan_checks.check_zmp(scenario, humanoid, plan)
    plan_checks.check_step_geometry(scenario, plan)
    plan_checks.check_limits(humanoid, plan)
    plan_checks.check_smoothness(plan)
