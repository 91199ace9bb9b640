"""Every registered robot stands for 2 s on its drives (full actuator model, default bus
delays)."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from rh2_sim.plant import Plant, add_joint_drive
from rh2_sim.robot import ContactParams, build_spec, load_actuators, static_torques

DURATION_S = 2.0
SLIDE_TOL_M = 1e-3
FORCE_REL_TOL = 0.01
SINK_REL_TOL = 0.05
JOINT_TOL_RAD = 1e-3
AVERAGE_S = 0.2
"""The contact force is averaged over the last 0.2 s: the drives keep a ±1 % force ripple
at ≈ 28 Hz (RH-2 and Talos alike), so one sample says little about the mean."""


@pytest.fixture(scope="module")
def standing_run(robot):
    description = robot.description()
    actuators = load_actuators(robot.actuators_path)
    names = robot.joint_names
    elements = []

    def record(*args, **kwargs):
        el = add_joint_drive(*args, **kwargs)
        elements.append(el)
        return el

    spec = build_spec(description, drives={n: a.params for n, a in actuators.items()},
                      add_drive=record, root_height_m=robot.root_height_m())
    model = spec.compile()
    ratio = np.array([[actuators[n].params.gear.ratio for n in names]])
    stiffness = np.array([actuators[n].params.stiffness_nm_per_rad for n in names])
    plant = Plant(model, [elements], ratio)
    pose = robot.standing_pose()
    qpos = pose.mujoco_qpos(model)
    qpos[2] -= ContactParams().sink_m  # start at the resting sink
    plant.reset(qpos=qpos)
    # Stiff position loop: drivers hold the motors where the springs carry gravity.
    tau = static_torques(pose, ("left_sole", "right_sole"), model=robot.pinocchio_model())
    setpoint = pose.joint_positions_rad + tau / stiffness
    zero = np.zeros((1, len(names)))
    plant.set_command(setpoint[None], zero, zero)
    plant.data.qpos[plant.rotor_qpos] = ratio * setpoint[None]
    mujoco.mj_forward(model, plant.data)
    d = plant.data
    soles = [model.site(s).id for s in ("left_sole", "right_sole")]
    start = d.site_xpos[soles].copy()
    trunk_z = []
    n_chunks = int(round(DURATION_S / model.opt.timestep / 10))
    average_from = n_chunks - int(round(AVERAGE_S / model.opt.timestep / 10))
    forces = np.zeros(6)
    fz_samples = []
    for chunk in range(n_chunks):
        plant.step(10)
        trunk_z.append(d.body("trunk").xpos[2])
        if chunk >= average_from:
            total = 0.0
            for i in range(d.ncon):
                mujoco.mj_contactForce(model, d, i, forces)
                total += forces[0]
            fz_samples.append(total)
    fz = float(np.mean(fz_samples))
    return model, d, pose, start, d.site_xpos[soles].copy(), np.array(trunk_z), fz, plant


def test_does_not_fall(standing_run):
    _, _, pose, _, _, trunk_z, _, plant = standing_run
    assert np.all(np.abs(trunk_z - pose.base_position_m[2]) < 0.01)
    np.testing.assert_allclose(plant.link_position()[0], pose.joint_positions_rad,
                               atol=JOINT_TOL_RAD)


def test_feet_do_not_slide(standing_run):
    _, _, _, start, end, _, _, _ = standing_run
    assert np.max(np.linalg.norm((end - start)[:, :2], axis=1)) < SLIDE_TOL_M


def test_contact_forces_carry_the_weight(standing_run):
    model, d, _, _, end, _, fz, _ = standing_run
    weight = float(np.sum(model.body_mass)) * -model.opt.gravity[2]
    assert fz == pytest.approx(weight, rel=FORCE_REL_TOL)
    assert d.ncon == 8  # four corners per sole


def test_sink_matches_the_contact_design(standing_run):
    _, _, _, _, end, _, _, _ = standing_run
    np.testing.assert_allclose(-end[:, 2], ContactParams().sink_m, rtol=SINK_REL_TOL)
