"""From a scenario to a :class:`~rh2_sim.planning.gait_plan.GaitPlan`.

1. Soles start where the robot's neutral pose puts them (flat on z = 0, centred on x = 0);
   the scenario's ``[step]``, ``[walk]`` or ``[[footsteps]]`` is a
   :class:`~rh2_sim.planning.gait.Gait` from there
   (:func:`~rh2_sim.planning.walk_gait.scenario_gait`), or any gait passed in.
2. The contact schedule gives support polygons, the swing-foot polynomials and ZMP targets.
3. The CoM is planned with the cart-table ZMP QP (:mod:`rh2_sim.planning.zmp_planner`).
4. Every control-clock sample is solved by the whole-body IK (placo), and the joint
   velocities and accelerations follow analytically (:mod:`rh2_sim.planning.task_rates`).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from rh2_sim.errors import ParameterError
from rh2_sim.planning.contact_schedule import ContactSchedule
from rh2_sim.planning.gait import Gait
from rh2_sim.planning.gait_plan import GaitPlan
from rh2_sim.planning.ik import IKTargets, WholeBodyIK, yaw_rotation
from rh2_sim.planning.infeasible import InfeasiblePlanError
from rh2_sim.planning.multibody_zmp import multibody_zmp_m
from rh2_sim.planning.robot import HumanoidModel
from rh2_sim.planning.scenario import Scenario
from rh2_sim.planning.task_rates import TaskRates
from rh2_sim.planning.walk_gait import scenario_gait
from rh2_sim.planning.zmp_planner import ComPlan, plan_com
from rh2_sim.resources import recorded_path

__all__ = ["plan_gait", "control_times_s", "schedule_and_com"]


def _control_times_s(duration_s: float, control_dt_s: float) -> np.ndarray:
    n_t = int(np.floor(duration_s / control_dt_s + 1e-9)) + 1
    return control_dt_s * np.arange(n_t)


def control_times_s(scenario: Scenario) -> np.ndarray:
    """Samples ``k · control_dt_s`` covering the scenario's duration [s], shape (n_t,)."""
    return _control_times_s(scenario.plan_duration_s, scenario.timing.control_dt_s)


def _check_plannable(gait: Gait, planning_dt_s: float) -> None:
    """Refuse, before any work, a moving span that is not a whole number of planning steps
    (the CoM's jerk grid)."""
    t0, t1 = gait.moving_span_s
    steps = (t1 - t0) / planning_dt_s
    if t1 <= t0 or abs(steps - round(steps)) > 1e-6:
        raise ParameterError("gait moving span", f"{t0:g}-{t1:g} s",
                             f"a positive whole multiple of timing.planning_dt_s = "
                             f"{planning_dt_s:g} s (from the end of the first phase to the "
                             "start of the last)")


def schedule_and_com(scenario: Scenario, robot: HumanoidModel,
                     gait: Gait | None = None) -> tuple[ContactSchedule, ComPlan, np.ndarray]:
    """The contact schedule of ``gait`` (default: the scenario's ``[step]`` from the robot's
    neutral soles), its CoM plan and the control-clock samples [s] covering it."""
    gait = gait if gait is not None else scenario_gait(scenario, robot.neutral_soles_m())
    _check_plannable(gait, scenario.timing.planning_dt_s)
    schedule = ContactSchedule(gait, scenario.robot.sole_length_m, scenario.robot.sole_width_m)
    t = _control_times_s(gait.duration_s, scenario.timing.control_dt_s)
    com_plan = plan_com(schedule, scenario.com, scenario.timing.planning_dt_s, t,
                        float(np.linalg.norm(robot.model.gravity.linear)))
    return schedule, com_plan, t


def _supports(schedule: ContactSchedule, phase: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    polygons = schedule.polygons()
    width = max(p.vertices.shape[0] for p in polygons)
    padded = np.array(
        [
            np.vstack([p.vertices, np.repeat(p.vertices[-1:], width - len(p.vertices), 0)])
            for p in polygons
        ]
    )
    counts = np.array([p.vertices.shape[0] for p in polygons])
    return padded[phase], counts[phase]


def _margins_m(polygons: tuple, phase: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Distance [m] of each point (n, 2) inside the polygon of its phase, shape (n,)."""
    out = np.empty(points.shape[0])
    for k in np.unique(phase):
        sel = phase == k
        out[sel] = polygons[k].margin_m(points[sel])
    return out


def _check_velocity_limits(robot: HumanoidModel, t: np.ndarray, qd: np.ndarray,
                           gait: Gait) -> float:
    """The largest |θ̇| / limit of the plan; refuse a plan above 1, naming the joint, the time
    and the gait's phase then, and the limit."""
    limit = robot.velocity_limit_rad_per_s
    ratio = np.abs(qd) / np.where(limit > 0.0, limit, np.inf)
    k, j = np.unravel_index(np.argmax(ratio), ratio.shape)
    if ratio[k, j] > 1.0:
        raise InfeasiblePlanError(
            f"{robot.spec.joint_names[j]} needs {abs(qd[k, j]):.3g} rad/s at t = {t[k]:.4f} s "
            f"({gait.phases[int(gait.phase_index(t[k])[0])].name}), "
            f"above its URDF velocity limit {limit[j]:.3g} rad/s; slow the gait down"
        )
    return float(ratio[k, j])


WHOLE_BODY_ZMP_PASSES = 1
"""A walk's (``[walk]``/``[[footsteps]]``, any gait but the scenario's own ``[step]``) CoM
is planned again this many times with the
whole-body ZMP's offset from the cart-table one (the swing leg's momentum, from the
previous pass's IK, :func:`~rh2_sim.planning.zmp_planner.plan_com`'s ``zmp_offset_m``), so
that the ZMP the robot produces, not the cart-table model's, tracks the stance sole's
centre. The paper's ``[step]`` keeps the cart-table plan (0 passes)."""


def _whole_body(robot: HumanoidModel, schedule: ContactSchedule, com_plan: ComPlan,
                t: np.ndarray) -> tuple:
    """Whole-body IK of every sample ``t`` [s] for the schedule's soles and ``com_plan``:
    (q, v, a) of shape (n_t, nq), (n_t, nv), (n_t, nv), the largest position [m] and angle
    [rad] residuals, and the solver (its iteration count)."""
    com, com_vel, com_acc = com_plan.evaluate(t)
    soles = schedule.sole_states(t)
    left, right = soles["left"], soles["right"]
    yaws = schedule.sole_yaws(t)
    (yl, wl, al), (yr, wr, ar) = yaws["left"], yaws["right"]
    trunk = schedule.trunk_yaws(t)
    zeros2 = np.zeros(2)
    ik, rates = WholeBodyIK(robot), TaskRates(robot)
    nq, nv = robot.model.nq, robot.model.nv
    q_all, v_all, a_all = np.empty((t.size, nq)), np.empty((t.size, nv)), np.empty((t.size, nv))
    pos_err = ang_err = 0.0
    guess = None
    for k, tk in enumerate(t):
        # the trunk's heading: midway between the soles at rest, the turn spread over the
        # step cycle (ContactSchedule.trunk_yaws)
        trunk_yaw, trunk_rate, trunk_acc = (float(trunk[0][k]), float(trunk[1][k]),
                                            float(trunk[2][k]))
        targets = IKTargets(left[0][k], right[0][k], com[k], yaw_rotation(trunk_yaw),
                            float(yl[k]), float(yr[k]))
        q = ik.solve(targets, float(tk), guess)
        e_pos, e_ang = ik.last_residuals
        pos_err, ang_err = max(pos_err, e_pos), max(ang_err, e_ang)
        task_vel = np.concatenate([left[1][k], zeros2, [wl[k]], right[1][k], zeros2, [wr[k]],
                                   com_vel[k], zeros2, [trunk_rate]])
        task_acc = np.concatenate([left[2][k], zeros2, [al[k]], right[2][k], zeros2, [ar[k]],
                                   com_acc[k], zeros2, [trunk_acc]])
        q_all[k] = q
        v_all[k], a_all[k] = rates.solve(q, task_vel, task_acc)
        if k + 1 < t.size:  # start the next sample's Newton iterations from the Taylor step
            dt = t[k + 1] - tk
            guess = pin.integrate(robot.model, q, v_all[k] * dt + 0.5 * a_all[k] * dt**2)
    return q_all, v_all, a_all, pos_err, ang_err, ik


def plan_gait(scenario: Scenario, robot: HumanoidModel | None = None,
              gait: Gait | None = None) -> GaitPlan:
    """Plan ``scenario``'s step, or ``gait`` (footsteps and phases from the robot's neutral
    soles) with the scenario's CoM, robot and clocks; ``robot`` defaults to the scenario's
    URDF.

    Raises :class:`~rh2_sim.planning.infeasible.InfeasiblePlanError` when no plan keeps
    the ZMP margin, the IK cannot reach a target or a joint would exceed its limits.
    """
    robot = robot or HumanoidModel(scenario.robot)
    own_step = gait is None and scenario.kind == "step"
    schedule, com_plan, t = schedule_and_com(scenario, robot, gait)
    gait = schedule.gait
    q_all, v_all, a_all, pos_err, ang_err, ik = _whole_body(robot, schedule, com_plan, t)
    passes = 0 if own_step else WHOLE_BODY_ZMP_PASSES
    if passes:  # a gait too fast for the joints is refused as such, before the next QP
        _check_velocity_limits(robot, t, v_all[:, robot.v_index], gait)
    for _ in range(passes):  # a walk: plan the CoM for the ZMP the whole body makes
        offset = multibody_zmp_m(robot.model, q_all, v_all, a_all) - com_plan.zmp_m(t)
        com_plan = plan_com(schedule, scenario.com, scenario.timing.planning_dt_s, t,
                            float(np.linalg.norm(robot.model.gravity.linear)),
                            zmp_offset_m=offset)
        q_all, v_all, a_all, pos_err, ang_err, ik = _whole_body(robot, schedule, com_plan, t)
    com, com_vel, com_acc = com_plan.evaluate(t)
    zmp = com_plan.zmp_m(t)
    phase = schedule.phase_index(t)
    polygons = schedule.polygons()
    margin = _margins_m(polygons, phase, zmp)
    soles = schedule.sole_states(t)
    left, right = soles["left"], soles["right"]
    qd = v_all[:, robot.v_index]
    velocity_ratio = _check_velocity_limits(robot, t, qd, gait)
    vertices, counts = _supports(schedule, phase)
    whole_body_zmp = multibody_zmp_m(robot.model, q_all, v_all, a_all)
    whole_body_margin = _margins_m(polygons, phase, whole_body_zmp)
    timing = scenario.timing
    steps = gait.footsteps
    metadata = {
        "scenario": scenario.name,
        "urdf_path": recorded_path(scenario.robot.urdf_path),
        "robot_mass_kg": robot.mass_kg,
        "duration_s": gait.duration_s,
        "control_dt_s": timing.control_dt_s,
        "planning_dt_s": timing.planning_dt_s,
        "lift_off_s": steps[0].lift_off_s if steps else None,
        "touchdown_s": steps[-1].touchdown_s if steps else None,
        **({"swing_leg": scenario.step.swing_leg, "stride_m": scenario.step.stride_m,
            "lift_height_m": scenario.step.lift_height_m} if own_step else {}),
        "com_height_m": scenario.com.height_m,
        "zmp_margin_required_m": scenario.com.zmp_margin_m,
        "com_whole_body_zmp_passes": passes,
        "zmp_margin_achieved_m": float(margin.min()),
        "zmp_margin_achieved_at_s": float(t[int(np.argmin(margin))]),
        "zmp_margin_multibody_m": float(whole_body_margin.min()),
        "zmp_multibody_max_deviation_m": float(np.linalg.norm(whole_body_zmp - zmp, axis=1).max()),
        "ik_max_position_error_m": pos_err,
        "ik_max_angle_error_rad": ang_err,
        "ik_max_iterations": ik.max_iterations_used,
        "max_velocity_limit_ratio": velocity_ratio,
    }
    return GaitPlan(
        time_s=t,
        joint_names=scenario.robot.joint_names,
        q_rad=q_all[:, robot.q_index],
        qd_rad_per_s=qd,
        qdd_rad_per_s2=a_all[:, robot.v_index],
        configuration=q_all,
        generalized_velocity=v_all,
        generalized_acceleration=a_all,
        left_sole_m=left[0],
        right_sole_m=right[0],
        com_m=com,
        com_velocity_m_per_s=com_vel,
        com_acceleration_m_per_s2=com_acc,
        zmp_m=zmp,
        zmp_margin_m=margin,
        whole_body_zmp_m=whole_body_zmp,
        support_vertices_m=vertices,
        support_vertex_count=counts,
        phase=phase,
        gait=gait,
        metadata=metadata,
    )
