"""The walk's initial stance: the plan's first sample, without planning the rest.

The walk starts (and settles, and pre-rolls) in the configuration of its plan's sample
t = 0: the whole-body IK of the neutral soles and the CoM at ``com.height_m`` above the
soles' midpoint. :func:`initial_configuration` computes exactly that sample the way
:func:`~rh2_sim.planning.plan_gait` does (same contact schedule, same CoM plan evaluated
at t = 0, same IK from the same initial guess), so the actuator sizing and the generated
model's ``stand`` keyframe use the very pose the walk stands in.
"""

from __future__ import annotations

import numpy as np

from rh2_sim.planning.ik import IKTargets, WholeBodyIK
from rh2_sim.planning.planner import schedule_and_com
from rh2_sim.planning.robot import HumanoidModel
from rh2_sim.planning.scenario import Scenario

__all__ = ["initial_configuration", "initial_joint_positions_rad"]


def initial_configuration(scenario: Scenario, robot: HumanoidModel | None = None) -> np.ndarray:
    """Pinocchio free-flyer configuration (x, y, z, qx, qy, qz, qw, joints in URDF order)
    of ``plan_gait(scenario).configuration[0]`` [m, rad], shape (nq,)."""
    robot = robot or HumanoidModel(scenario.robot)
    schedule, com_plan, _ = schedule_and_com(scenario, robot)
    t = np.zeros(1)
    com = com_plan.evaluate(t)[0]
    soles = schedule.sole_states(t)
    targets = IKTargets(soles["left"][0][0], soles["right"][0][0], com[0], np.eye(3))
    return WholeBodyIK(robot).solve(targets, 0.0)


def initial_joint_positions_rad(scenario: Scenario,
                                robot: HumanoidModel | None = None) -> np.ndarray:
    """The joints of :func:`initial_configuration` in ``scenario.robot.joint_names`` order
    [rad], shape (n_j,)."""
    robot = robot or HumanoidModel(scenario.robot)
    return initial_configuration(scenario, robot)[robot.q_index]
