"""The compiled per-physics-step loop (rh2_sim.plant.native) is the Python loop, bit for bit.

The plant steps MuJoCo one step at a time with Python in between when a motor encoder is
quantised or the friction is load-dependent; the compiled loop does the same work. Each
test runs the same plant twice, once with the compiled loop and once with the Python loop
(``plant._kernel = None``), and compares the whole state with ``np.array_equal``.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from rh2_sim.bus import BusTiming, CommandBuffer
from rh2_sim.params import ActuatorParams, BusParams, EncoderParams, JointFixtureParams
from rh2_sim.plant import build_fixture, native

DT = 1e-4
CYCLE = 24


def _actuator(motor_counts: int = 0, mu: float = 0.0, backlash_rad: float = 0.0):
    base = ActuatorParams(encoder=EncoderParams(motor_counts_per_rev=motor_counts),
                          backlash_rad=backlash_rad)
    return replace(base, friction=replace(base.friction, load_coefficient=mu))


def _run(actuators, delays_steps, native_loop: bool, ticks: int = 16):
    """Drive the fixture rows with a sine command for ``ticks`` control cycles, odd ticks
    with :meth:`Plant.step`, even ones with a load (:meth:`Plant.step_with_load`); returns
    the per-tick state and the final arrays."""
    buses = [BusParams(sensor_delay_s=0.0, actuator_delay_s=k * DT, cycle_s=CYCLE * DT)
             for k in delays_steps]
    plant = build_fixture([JointFixtureParams(actuator=a) for a in actuators], buses)
    assert (plant._kernel is not None) is True  # built where this suite runs
    if not native_loop:
        plant._kernel = None
    n = plant.shape[0]
    plant.reset(0.0)
    quantised = plant._any_motor_quantised
    if quantised:
        timing = BusTiming.build(buses, plant.shape, DT)
        plant.driver_commands = CommandBuffer(timing, plant.command_triplets())
    trace = []
    for tick in range(ticks):
        rows = np.arange(1, n + 1)[:, None]
        plant.set_command(0.05 * np.sin(0.4 * tick) * rows, 0.3 * np.cos(0.4 * tick) * rows,
                          -2.0 * np.sin(0.4 * tick) * rows)
        if quantised:
            plant.driver_commands.push(CYCLE * tick, plant.command_triplets())
        if tick % 2:
            plant.step(CYCLE)
        else:
            load = 6.0 + tick + np.linspace(0.0, 1.0, CYCLE)[:, None, None] * np.ones((1, n, 1))
            plant.step_with_load(load)
        trace.append(np.concatenate([plant.data.qpos, plant.data.qvel, plant.data.act,
                                     plant.model.dof_frictionloss]))
    final = (plant.data.qpos.copy(), plant.data.qvel.copy(), plant.data.act.copy(),
             plant.data.ctrl.copy(), plant.data.qfrc_applied.copy(),
             plant.model.dof_frictionloss.copy(), plant.data.time)
    return np.array(trace), final


CASES = {
    "encoder+friction+backlash, every row": ([_actuator(2000, 0.05, 3e-4)] * 2, [20, 20]),
    "encoder only": ([_actuator(2000)] * 2, [20, 20]),
    "friction only (no quantised encoder)": ([_actuator(0, 0.3, 1e-3)] * 2, [3, 3]),
    "mixed rows, per-row delays": ([_actuator(2000, 0.05, 3e-4), _actuator(500),
                                    _actuator(0, 0.3)], [20, 7, 3]),
}


@pytest.mark.parametrize("case", list(CASES))
def test_the_compiled_loop_moves_the_plant_bit_for_bit_as_the_python_loop(case):
    actuators, delays = CASES[case]
    trace_c, final_c = _run(actuators, delays, native_loop=True)
    trace_py, final_py = _run(actuators, delays, native_loop=False)
    assert np.ptp(trace_py[:, 0]) > 0.0  # the joints moved
    assert np.array_equal(trace_c, trace_py)
    for a, b in zip(final_c, final_py, strict=True):
        assert np.array_equal(a, b)


def test_the_compiled_loop_restores_the_controls_last_sent():
    """As the Python loop: after the steps the controls are the last command sent, not the
    per-step quantised ones."""
    _, (*_, ctrl_c, _, _, _) = _run([_actuator(2000, 0.05)], [20], native_loop=True, ticks=3)
    _, (*_, ctrl_py, _, _, _) = _run([_actuator(2000, 0.05)], [20], native_loop=False, ticks=3)
    assert np.array_equal(ctrl_c, ctrl_py)


def test_rh2_sim_native_0_turns_the_compiled_loop_off(monkeypatch):
    monkeypatch.setenv("RH2_SIM_NATIVE", "0")
    assert native._load.__wrapped__() is None
    monkeypatch.setenv("RH2_SIM_NATIVE", "1")
    assert native._load.__wrapped__() is not None
