"""Planning: a ZMP-planned step and whole-body IK to joint references on the control clock.

Scenario (``gaits/*.toml``) → gait (footsteps and phases) → contact schedule → CoM by a
cart-table ZMP QP → swing-foot polynomials → placo whole-body IK per control sample →
:class:`GaitPlan` (which carries the gait).
"""

from rh2_sim.planning.contact_schedule import ContactSchedule
from rh2_sim.planning.figure import plot_plan
from rh2_sim.planning.gait import Foothold, Footstep, Gait, Phase
from rh2_sim.planning.gait_plan import GaitPlan
from rh2_sim.planning.ik import IKTargets, WholeBodyIK
from rh2_sim.planning.infeasible import InfeasiblePlanError
from rh2_sim.planning.lipm import JerkBasis
from rh2_sim.planning.multibody_zmp import multibody_zmp_m
from rh2_sim.planning.planner import control_times_s, plan_gait
from rh2_sim.planning.robot import HumanoidModel
from rh2_sim.planning.scenario import (
    ClosedLoopSpec,
    ComSpec,
    RobotSpec,
    Scenario,
    StepSpec,
    TimingSpec,
)
from rh2_sim.planning.scenario_loader import load_scenario, scenario_from_dict, scenario_to_toml
from rh2_sim.planning.step_gait import gait_from_footsteps, phases_for_footsteps, step_gait
from rh2_sim.planning.support import SupportPolygon
from rh2_sim.planning.swing import SwingTrajectory
from rh2_sim.planning.task_rates import TaskRates
from rh2_sim.planning.zmp_planner import ComPlan, plan_com

__all__ = [
    "ClosedLoopSpec",
    "ComPlan",
    "ComSpec",
    "ContactSchedule",
    "Foothold",
    "Footstep",
    "Gait",
    "GaitPlan",
    "HumanoidModel",
    "IKTargets",
    "InfeasiblePlanError",
    "JerkBasis",
    "Phase",
    "RobotSpec",
    "Scenario",
    "StepSpec",
    "SupportPolygon",
    "SwingTrajectory",
    "TaskRates",
    "TimingSpec",
    "WholeBodyIK",
    "control_times_s",
    "gait_from_footsteps",
    "load_scenario",
    "multibody_zmp_m",
    "phases_for_footsteps",
    "plan_com",
    "plan_gait",
    "plot_plan",
    "scenario_from_dict",
    "scenario_to_toml",
    "step_gait",
]
