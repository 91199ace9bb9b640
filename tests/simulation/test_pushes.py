"""Pushes: a force F for T changes a free body's momentum by exactly F·T, whatever the
control cycle's blocks (tests/simulation/test_pushes.py)."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from rh2_sim.errors import ParameterError
from rh2_sim.params.disturbances import Push
from rh2_sim.simulation.pushes import PushSchedule

_FREE_BODY = """<mujoco><option timestep="0.0002" gravity="0 0 0"/>
<worldbody><body name="box" pos="0 0 1"><freejoint/>
<geom type="box" size="0.1 0.2 0.3" mass="3.7"/></body></worldbody></mujoco>"""


class _Stepped:
    """The part of a Plant the schedule uses: model, data, step(n)."""

    def __init__(self, model):
        self.model, self.data = model, mujoco.MjData(model)

    def step(self, n):
        mujoco.mj_step(self.model, self.data, n)


@pytest.mark.parametrize("cycle_steps", [1, 7, 12, 1000])
def test_push_changes_momentum_by_f_times_t(cycle_steps):
    """start 0.0046 s and stop 0.0046 + 0.0302 s fall inside blocks of 7 and 12 steps:
    the split blocks still push for exactly 151 physics steps."""
    model = mujoco.MjModel.from_xml_string(_FREE_BODY)
    plant = _Stepped(model)
    force = np.array([60.0, -25.0, 4.0])
    pushes = PushSchedule([Push(body="box", start_s=0.0046, duration_s=0.0302,
                                force_n=tuple(force))], model, 0.0002)
    mass = float(model.body("box").mass[0])
    for block in range(0, 2000, cycle_steps):
        if pushes.touches(block, cycle_steps):
            pushes.step(plant, block, cycle_steps)
        else:
            plant.step(cycle_steps)
    momentum = mass * plant.data.qvel[:3]
    np.testing.assert_allclose(momentum, force * 0.0302, rtol=0, atol=1e-9)
    assert not plant.data.xfrc_applied.any()  # cleared after the push


def test_two_pushes_on_one_body_add_up():
    model = mujoco.MjModel.from_xml_string(_FREE_BODY)
    plant = _Stepped(model)
    pushes = PushSchedule([Push(body="box", start_s=0.001, duration_s=0.002,
                                force_n=(10.0, 0.0, 0.0)),
                           Push(body="box", start_s=0.002, duration_s=0.002,
                                force_n=(0.0, 5.0, 0.0))], model, 0.0002)
    for block in range(0, 100, 12):
        pushes.step(plant, block, 12)
    momentum = float(model.body("box").mass[0]) * plant.data.qvel[:3]
    np.testing.assert_allclose(momentum, [0.02, 0.01, 0.0], atol=1e-12)


def test_push_on_unknown_body_lists_the_bodies():
    model = mujoco.MjModel.from_xml_string(_FREE_BODY)
    with pytest.raises(ParameterError, match="disturbances.body.*box"):
        PushSchedule([Push(body="bx")], model, 0.0002)


def test_push_off_the_physics_grid_is_refused():
    model = mujoco.MjModel.from_xml_string(_FREE_BODY)
    with pytest.raises(ParameterError, match="disturbances.start_s"):
        PushSchedule([Push(body="box", start_s=0.00011)], model, 0.0002)


@pytest.mark.parametrize("kwargs, field", [
    ({"duration_s": -0.1}, "disturbances.duration_s"),
    ({"duration_s": float("nan")}, "disturbances.duration_s"),
    ({"start_s": float("nan")}, "disturbances.start_s"),
    ({"force_n": (0.0, float("nan"), 0.0)}, "disturbances.force_n"),
    ({"force_n": (1.0, 2.0)}, "disturbances.force_n"),
    ({"kind": "shove"}, "disturbances.kind"),
])
def test_bad_push_values(kwargs, field):
    with pytest.raises(ParameterError, match=field.replace(".", r"\.")):
        Push(**kwargs)


def test_push_on_the_robot_in_the_air_through_the_closed_loop():
    """The walk's legs, gravity off, high above the floor, under their i-PID controllers
    (the stepper's 12-step blocks): a push on the trunk starting and ending mid-block
    changes the whole robot's linear momentum by F·T (internal forces cancel). A semi-implicit
    integrator conserves a moving multibody's momentum only to O(dt) (1e-6 here), far
    below one physics step of push, F·dt = 0.012 N·s; the free body above is exact."""
    from rh2_sim.bus import BusTiming, EncoderNoise
    from rh2_sim.params import BusParams
    from rh2_sim.robot.mjcf import ROOT_JOINT_NAME
    from rh2_sim.robot.registry import robot_entry
    from rh2_sim.simulation import ClosedLoopStepper
    from rh2_sim.walk.gains import load_leg_gains
    from rh2_sim.walk.legs import build_leg_plant

    bus = BusParams()
    legs = build_leg_plant(bus)
    model = legs.model
    model.opt.gravity[:] = 0.0
    qpos = model.qpos0.copy()
    qpos[model.joint(ROOT_JOINT_NAME).qposadr[0] + 2] += 1.0  # 1 m up: no contact
    controller = load_leg_gains("ipid", robot_entry("rh2").gains_path).build(legs.joint_names)
    timing = BusTiming.build(bus, legs.plant.shape, 0.0002)

    class _Hold:
        def __call__(self, t):
            from rh2_sim.control.base import Reference
            zero = np.zeros(legs.plant.shape)
            return Reference(zero, zero, zero)

    force = np.array([0.0, 60.0, -20.0])
    pushes = PushSchedule([Push(body="trunk", start_s=0.0106, duration_s=0.0204,
                                force_n=tuple(force))], model, 0.0002)
    stepper = ClosedLoopStepper(legs.plant, controller, _Hold(), timing,
                                EncoderNoise(0.0, np.random.default_rng(0)), pushes=pushes)
    stepper.reset(qpos)
    data = legs.plant.data
    mujoco.mj_subtreeVel(model, data)
    before = model.body("trunk").subtreemass[0] * data.subtree_linvel[1].copy()
    for k in range(20):  # 48 ms, 12 physics steps a tick
        stepper.tick(k)
    mujoco.mj_subtreeVel(model, data)
    after = model.body("trunk").subtreemass[0] * data.subtree_linvel[1]
    np.testing.assert_allclose(after - before, force * 0.0204, rtol=0, atol=1e-5)
