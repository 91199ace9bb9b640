"""Recorders: what a closed-loop run keeps, one channel each, filled from the stepper.

A recorder follows :class:`Recorder`: ``start(n_tick, stepper)`` once after the stepper's
reset (allocate), ``record(k, stepper)`` at every tick between the stepper's ``send`` and
``advance`` (the state and the tick's values are tick k's), ``result()`` at the end. The
walk's body recorder (:class:`rh2_sim.walk.bodies.BodyRecorder`) is one too.
"""

from __future__ import annotations

from typing import Any, Protocol

import numpy as np

from rh2_sim.simulation.recording import Recording
from rh2_sim.simulation.stepper import ClosedLoopStepper

__all__ = ["Recorder", "JointRecorder", "VoltageDemandRecorder", "WindingTemperatureRecorder"]


class Recorder(Protocol):
    """One channel of a closed-loop run's record."""

    def start(self, n_tick: int, stepper: ClosedLoopStepper) -> None:
        """Prepare for ``n_tick`` ticks of ``stepper`` (already reset)."""

    def record(self, k: int, stepper: ClosedLoopStepper) -> None:
        """Keep tick ``k`` (called after ``stepper.send(k)``, before ``advance``)."""

    def result(self) -> Any:
        """What was recorded."""


class JointRecorder:
    """The joint recording (:class:`~rh2_sim.simulation.Recording`): every drive's angles,
    set-point, current, driver output, spring torque, load and bus flags, per tick."""

    def start(self, n_tick: int, stepper: ClosedLoopStepper) -> None:
        shape = (n_tick, *stepper.shape)
        self.stepper = stepper
        self.time_s = np.arange(n_tick) * stepper.cycle_s
        # preallocated, filled in place tick by tick; what cannot change without faults or
        # a load is filled once
        (self.link, self.encoder, self.motor, self.setpoint, self.current, self.u_m,
         self.spring, self.load) = (np.empty(shape) for _ in range(8))
        self.saturated = np.empty(shape, dtype=bool)
        self.valid = np.ones(shape, dtype=bool)
        self.delivered = np.ones(shape, dtype=bool)
        self._faults = stepper.faults is not None
        self._load = stepper.load
        if self._load is None:
            self.load[:] = 0.0
        # the drivers' law (u_m, clamp) is evaluated over blocks of ticks from its inputs
        # noted at each tick: element-wise, the same numbers as tick by tick
        block = (min(self.law_block_ticks, n_tick), *stepper.shape)
        self._law_controls = np.empty((3, *block))
        self._law_inputs = tuple(np.empty(block) for _ in range(3))
        self._law_from = 0  # first tick whose law is not evaluated yet
        self._recorded = 0
        # the plant's readings of a tick in one compiled call (the same numbers), or None
        self._state = stepper.plant.state_recorder(self.motor, self.current, self.spring,
                                                   self._law_inputs)

    law_block_ticks = 256
    """Ticks of driver-law inputs kept before they are evaluated together."""

    def record(self, k: int, stepper: ClosedLoopStepper) -> None:
        plant = stepper.plant
        self.link[k] = stepper.link_rad
        self.encoder[k] = stepper.encoder_rad
        slot = k - self._law_from
        encoder, velocity, integral = self._law_inputs
        state = self._state
        if state is not None and 0 <= slot and k < self.motor.shape[0]:  # compiled: motor,
            # current, spring and the law's inputs (rows k and slot exist: no bounds checks)
            state.record(k, slot)
        else:
            np.divide(plant.motor_position(), plant.gear_ratio, out=self.motor[k])
            self.current[k] = plant.current_a()
            self.spring[k] = plant.spring_torque_nm()
            encoder[slot], velocity[slot], integral[slot] = plant.driver_law_inputs()
        if self._load is not None:
            self.load[k] = self._load(stepper.t_s)
        self.setpoint[k] = stepper.setpoint[0]
        self._law_controls[:, slot] = stepper.controls_in_effect
        self._recorded = k + 1
        if slot + 1 == encoder.shape[0]:
            self._evaluate_law(k + 1)
        if self._faults:
            self.valid[k] = stepper.sample_valid
            self.delivered[k] = stepper.command_delivered

    def _evaluate_law(self, stop: int) -> None:
        """u_m and the clamp flag of ticks [first not evaluated, ``stop``)."""
        start, n = self._law_from, stop - self._law_from
        if n > 0:
            law = self.stepper.plant.law
            demand = law.voltage_demand(self._law_controls[:, :n],
                                        *(a[:n] for a in self._law_inputs))
            self.u_m[start:stop], self.saturated[start:stop] = law.modulation(demand)
        self._law_from = stop

    def result(self) -> Recording:
        """The recording; θ_d at the ticks is evaluated once over the whole tick grid."""
        self._evaluate_law(self._recorded)
        reference = np.empty(self.link.shape)
        reference[:] = self.stepper.reference(
            np.broadcast_to(self.time_s[:, None, None], reference.shape)).position_rad
        return Recording(
            time_s=self.time_s, reference_rad=reference,
            link_rad=self.link, encoder_rad=self.encoder, motor_rad=self.motor,
            setpoint_rad=self.setpoint, current_a=self.current,
            voltage_modulation=self.u_m, saturated=self.saturated,
            spring_torque_nm=self.spring, load_nm=self.load, sample_valid=self.valid,
            command_delivered=self.delivered)


class VoltageDemandRecorder:
    """The drivers' unclamped voltage demand relative to the clamp, V_demand / V_max, per tick
    and drive, shape (n_tick, n_sim, n_joint) (signed; |·| ≥ 1 exactly where the joint
    recording flags ``saturated``).

    The joint recording keeps the voltage *after* the clamp and a clamp flag; both are flat
    where the motor saturates, so neither says how far beyond the supply a controller asks
    for. This channel is the same driver law at the same state and command in effect
    (:meth:`~rh2_sim.plant.Plant.driver_voltage_demand`, evaluated once by the stepper)
    without the clamp.
    """

    def start(self, n_tick: int, stepper: ClosedLoopStepper) -> None:
        self.demand = np.full((n_tick, *stepper.shape), np.nan)
        self._limit = stepper.plant.voltage_limit

    def record(self, k: int, stepper: ClosedLoopStepper) -> None:
        self.demand[k] = stepper.voltage_demand / self._limit

    def result(self) -> np.ndarray:
        """V_demand / V_max per tick [-]."""
        return self.demand


class WindingTemperatureRecorder:
    """Every drive's winding temperature T_w [°C] per tick, shape (n_tick, n_sim, n_joint)
    (the plant's thermal model must be on, :mod:`rh2_sim.plant.thermal`)."""

    def start(self, n_tick: int, stepper: ClosedLoopStepper) -> None:
        self.plant = stepper.plant
        self.temperature_c = np.empty((n_tick, *stepper.shape))

    def record(self, k: int, stepper: ClosedLoopStepper) -> None:
        self.temperature_c[k] = self.plant.winding_temperature_c()

    def result(self) -> np.ndarray:
        return self.temperature_c
