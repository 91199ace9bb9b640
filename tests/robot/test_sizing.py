"""The sizing holds the walk's own stance and reports each shipped gait's RMS and peak
joint torques (``rh2-sim model --check``)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from rh2_sim.cli import main
from rh2_sim.commands.model import _findings
from rh2_sim.errors import ConfigError
from rh2_sim.planning.initial_stance import initial_configuration
from rh2_sim.planning.robot_gaits import (
    planned_gait_torques,
    shipped_gaits,
    walk_scenario,
    walk_stance,
)
from rh2_sim.robot import robot_entry, static_torques
from rh2_sim.robot.sizing import BOTH_SOLES, GaitTorques, JointSizing
from rh2_sim.robot.statics import inverse_dynamics_torques

WITHIN_CONTINUOUS = {"rh2": False, "talos": True}
"""Per robot: whether every joint's load of every shipped gait is within its continuous
rating (RH-2's knees and left hip pitch are above it, reported as warnings)."""


STEP_GAITS = {"rh2": ("acyclic_step", "high_step_left", "short_step_right"),
              "talos": ("talos_step",)}
"""The one-step gaits sized here (``--gaits``); the multi-step walks take tens of seconds to
plan each (``rh2-sim model --check`` sizes them all by default)."""


def test_model_check_sizes_every_shipped_gait_by_default():
    assert {p.stem for p in shipped_gaits("rh2")} == {
        *STEP_GAITS["rh2"], "walk_forward", "turn_left", "walk_lateral",
        "acyclic_step_real_actuators"}
    assert {p.stem for p in shipped_gaits("talos")} == {*STEP_GAITS["talos"], "talos_walk"}
    with pytest.raises(ConfigError, match="'walk_forwrd' is not a shipped gait of rh2 "
                                          r"\(did you mean 'walk_forward'\?\)"):
        shipped_gaits("rh2", ["walk_forwrd"])


@pytest.fixture(scope="module")
def check(robot, walk_gait_plan):
    """(robot name, exit code, printed lines, the walk's plan) of
    ``model --robot R --check``, for each registered robot."""
    import contextlib
    import io

    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        code = main(["model", "--robot", robot.name, "--check", "--gaits",
                     ",".join(STEP_GAITS[robot.name])])
    return robot.name, code, out.getvalue().splitlines(), walk_gait_plan(robot.name)[1]


def _rows(lines: list[str], first: int, names: tuple[str, ...]) -> dict[str, list[str]]:
    rows = {}
    for line in lines[first:]:
        cells = line.split()
        if cells and cells[0] in names and cells[0] not in rows:
            rows[cells[0]] = cells
        if len(rows) == len(names):
            break
    return rows


def test_model_check_prints_the_robots_table(check):
    robot, code, lines, _ = check
    entry = robot_entry(robot)
    assert code == 0
    assert lines[0].startswith(f"{entry.label}: mass {entry.description().total_mass_kg:.2f} kg")
    rows = [line.split()[0] for line in lines[3:3 + len(entry.joint_names)]]
    assert rows == list(entry.joint_names)
    assert not any("stale" in line for line in lines)
    within = lines[-1] == "sizing: every joint within its continuous torque"
    assert within == WITHIN_CONTINUOUS[robot]


def test_initial_configuration_is_the_plans_first_sample(walk_gait_plan):
    scenario = walk_scenario("rh2")
    assert np.array_equal(initial_configuration(scenario),
                          walk_gait_plan("rh2")[1].configuration[0])  # plan_gait(scenario)


def test_the_sized_stance_is_the_walks_initial_stance(check):
    robot, _, lines, plan = check
    names = robot_entry(robot).joint_names
    rows = _rows(lines, 3, names)
    cols = [plan.joint_names.index(n) for n in names]
    printed = np.array([float(rows[n][3]) for n in names])  # the "stance [rad]" column
    np.testing.assert_allclose(printed, plan.q_rad[0, cols], atol=6e-4)
    pose = walk_stance(robot)
    np.testing.assert_array_equal(pose.joint_positions_rad, plan.q_rad[0, cols])
    np.testing.assert_array_equal(pose.base_position_m, plan.configuration[0][:3])


def test_rms_and_peak_per_joint_per_gait(check):
    robot, code, lines, _ = check
    gaits = [planned_gait_torques(p) for p in shipped_gaits(robot, STEP_GAITS[robot])]
    names = robot_entry(robot).joint_names
    assert gaits and all(g.joint_names == names for g in gaits)
    header = next(k for k, line in enumerate(lines) if line.startswith("joint torque per gait"))
    for g in gaits:
        assert f"{g.gait} ({g.duration_s:.2f} s)" in lines[header + 1]
    assert lines[header + 2].split()[:5] == ["joint", "RMS", "[Nm]", "peak", "[Nm]"]
    rows = _rows(lines, header + 3, names)
    actuators = robot_entry(robot)
    from rh2_sim.robot import load_actuators

    ratings = load_actuators(actuators.actuators_path)
    for joint, cells in rows.items():
        values = [float(x) for x in cells[1:]]
        for k, g in enumerate(gaits):
            rms, peak = g.of(joint)
            assert values[2 * k] == pytest.approx(rms, abs=0.051)
            assert values[2 * k + 1] == pytest.approx(peak, abs=0.051)
            assert rms <= peak
            over = rms > ratings[joint].continuous_torque_nm
            warned = any(line.startswith(f"WARNING {joint}: RMS") and f" {g.gait} " in line
                         for line in lines)
            assert warned == over, (joint, g.gait)
        assert values[-2:] == pytest.approx([ratings[joint].continuous_torque_nm,
                                             ratings[joint].peak_torque_nm], abs=0.051)
    assert code == 0  # above continuous is a warning; nothing is above a peak rating
    if any(line.startswith("WARNING") for line in lines):
        assert lines[-1].startswith("sizing: every joint within its peak torque; above")
    else:
        assert lines[-1] == "sizing: every joint within its continuous torque"


def test_inverse_dynamics_at_rest_is_the_static_torque():
    pose = walk_stance("rh2")
    model = robot_entry("rh2").pinocchio_model()
    zero = np.zeros(model.nv)
    for supports in (BOTH_SOLES, ("right_sole",)):
        np.testing.assert_allclose(
            inverse_dynamics_torques(model, pose.pinocchio_q(), zero, zero, supports),
            static_torques(pose, supports, model=model), atol=1e-9)


def test_single_support_torques_balance_the_whole_robot(walk_gait_plan):
    """In single support the stance foot alone carries the robot and the swing leg touches
    nothing: the swing leg's joint torques are its rows of M a + h alone."""
    scenario, plan = walk_gait_plan("rh2")  # walk_scenario("rh2"), plan_gait of it
    model = pin.buildModelFromUrdf(str(scenario.robot.urdf_path), pin.JointModelFreeFlyer())
    data = model.createData()
    k = int(np.flatnonzero(plan.phase == plan.phase_names.index("single_support"))[10])
    q, v, a = (plan.configuration[k], plan.generalized_velocity[k],
               plan.generalized_acceleration[k])
    tau = inverse_dynamics_torques(model, q, v, a, ("right_sole",))
    full = pin.rnea(model, data, q, v, a)
    left = [model.joints[model.getJointId(f"left_{j}")].idx_v - 6
            for j in ("hip_yaw", "hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll")]
    np.testing.assert_allclose(tau[left], full[6:][left], atol=1e-9)


def test_a_peak_above_its_rating_fails_and_rms_above_continuous_warns():
    gait = GaitTorques("g", ("right_knee",), 2.0, (50.0,), (130.0,), (1.0,))
    sizing = (JointSizing("right_knee", 30.0, 44.9, 120.0, (50.0,), (130.0,)),)
    warnings, failures = _findings((gait,), sizing)
    assert [w.split(":")[0] for w in warnings] == ["WARNING right_knee"]
    assert "RMS 50.0 N·m over g" in warnings[0]
    assert failures == ["FAILS right_knee: peak 130.0 N·m in g is above its peak rating "
                        "120.0 N·m"]
    ok = (JointSizing("right_knee", 30.0, 44.9, 120.0, (40.0,), (110.0,)),)
    assert _findings((gait,), ok) == ([], [])


def test_the_sized_gait_is_the_walks_default():
    from rh2_sim.commands.walk import DEFAULT_SCENARIO

    assert robot_entry("rh2").walk_gait == DEFAULT_SCENARIO.stem
    # Talos's shipped gaits: its step (the walk's default, whose stance the sizing uses)
    # and its walk (sized too)
    assert robot_entry("talos").walk_gait == "talos_step"
    assert [p.stem for p in shipped_gaits("talos")] == ["talos_step", "talos_walk"]
