"""The closed loop's stepper: MuJoCo physics, the CAN bus and a vectorised joint controller,
one control tick at a time, recording nothing.

Every per-tick quantity is an array (n_sim, n_joint): the stepper advances every row of its
plant together (the joint fixture's copies, or one walk's 12 joints) and assumes nothing
about what a row is. What is recorded is the recorders' business
(:mod:`rh2_sim.simulation.recorders`); :func:`~rh2_sim.simulation.run_closed_loop` joins
the two. Bus semantics: :mod:`rh2_sim.bus`.

Python runs only at control ticks (plus every physics step when an explicit load signal is
applied); between ticks ``mj_step(m, d, n)`` advances the physics.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import mujoco
import numpy as np

from rh2_sim.bus import BusTiming, CommandBuffer, FaultInjector
from rh2_sim.control.base import JointController, Observation
from rh2_sim.errors import ConfigError, DivergenceError
from rh2_sim.plant.plant import Plant
from rh2_sim.simulation.pushes import PushSchedule
from rh2_sim.simulation.signals import LoadSignal, ReferenceSignal

__all__ = ["ClosedLoopStepper", "RUNAWAY_LINK_RAD", "RUNAWAY_LINK_RAD_S"]

RUNAWAY_LINK_RAD = 100.0
"""|θ_l| beyond this [rad] (16 turns) is a runaway, whatever the reference."""
RUNAWAY_LINK_RAD_S = 1000.0
"""|ω_l| beyond this [rad/s] (≈ 9500 rpm at a geared joint) is a runaway velocity."""

_BAD_QACC = int(mujoco.mjtWarning.mjWARN_BADQACC)


def _check_mujoco_reset(plant: Plant, seen: int, t: float, raise_on_divergence: bool) -> int:
    """MuJoCo resets the data when an acceleration is not finite or huge (mjWARN_BADQACC);
    that is a divergence of every row of the batch, not a fresh start. Returns the count."""
    w = plant.data.warning[_BAD_QACC]
    if w.number > seen and raise_on_divergence:
        m = plant.model
        joint = m.joint(int(m.dof_jntid[w.lastinfo])).name if 0 <= w.lastinfo < m.nv else "?"
        raise DivergenceError(
            f"simulation diverged before t = {t:.4f} s: joint {joint!r} acceleration is not "
            f"finite or beyond 1e10 (MuJoCo reset the state)", time_s=t, where=joint)
    return int(w.number)


def _max_abs(values: np.ndarray) -> float:
    """max |values| (NaN if any is NaN), without ``ndarray.max``'s Python wrapper."""
    return _maximum_reduce(np.abs(values), axis=None)


_maximum_reduce = np.maximum.reduce


def _all_finite(values: np.ndarray) -> bool:
    """True when every value is finite: a finite sum says so in one reduction (NaN and ±inf
    propagate into it); only a non-finite sum (or one that overflowed) looks further."""
    return math.isfinite(_add_reduce(values, axis=None)) or bool(np.isfinite(values).all())


_add_reduce = np.add.reduce


def _runaway(values: np.ndarray, limit: float, quantity: str, unit: str, t: float,
             raise_on_divergence: bool) -> np.ndarray | None:
    """None if every |value| <= limit; else raise, or return the mask of runaway drives."""
    # |x| <= limit is False for NaN too: one reduction covers both checks
    if np.abs(values).max() <= limit:
        return None
    bad = ~np.isfinite(values) | (np.abs(values) > limit)
    if raise_on_divergence:
        i, j = np.argwhere(bad)[0]
        raise DivergenceError(
            f"simulation diverged at t = {t:.4f} s: drive ({i}, {j}) {quantity} = "
            f"{values[i, j]:.3g} {unit} (limit ±{limit:g} {unit})",
            time_s=t, where=f"drive ({i}, {j})")
    return bad


def _scalar_instants(reference: ReferenceSignal, shape: tuple[int, int], t_sc: np.ndarray,
                     t_ca: np.ndarray) -> bool:
    """True when the reference may be asked at float instants t ∓ T (one row, every drive
    with the same T_sc and the same T_ca, a reference that declares ``scalar_instant``):
    the same numbers as the arrays of instants, without forming and checking them."""
    return (shape[0] == 1 and bool(getattr(reference, "scalar_instant", False))
            and bool(np.all(t_sc == t_sc.flat[0])) and bool(np.all(t_ca == t_ca.flat[0])))


class ClosedLoopStepper:
    """Plant + bus + controller, advanced one control tick at a time.

    A tick k (t_k = k · cycle) is :meth:`send` then :meth:`advance` (:meth:`tick` does
    both): :meth:`send` reads the delayed encoder through the bus, runs the controller,
    writes its command into the drivers and the bus's :class:`~rh2_sim.bus.CommandBuffer`
    and notes the command in effect (the drivers' voltage law for it is evaluated when
    :attr:`voltage_demand`, :attr:`voltage_modulation` or :attr:`saturated` is first read
    before :meth:`advance`); :meth:`advance` steps
    the physics over one control period. Between the two the state is the tick's, and the
    attributes below hold what the tick computed (recorders read them there).

    With ``raise_on_divergence`` a NaN or runaway raises :class:`DivergenceError` naming the
    time, the drive and the quantity; otherwise the drive is flagged in :attr:`diverged` and
    the run goes on. Bus faults configured in ``timing`` draw from ``fault_rng`` (default: a
    generator seeded with 0 at :meth:`reset`, so runs are reproducible).
    ``before_control(k, stepper)``, if given, runs in :meth:`send` after the encoder is read
    and before the reference is evaluated and the controller steps (a balance stabilizer
    reading this tick's sensors and correcting the reference).
    """

    t_s: float
    """Time of the current tick [s]."""
    encoder_rad: np.ndarray
    """What the controller received at the tick [rad] (delayed encoder + noise)."""
    setpoint: np.ndarray
    """The command sent at the tick, joint side: (v, dv/dt, d²v/dt²), shape (3, n_sim, n_joint)
    [rad, rad/s, rad/s²] (non-finite set-points replaced by the actuation-time reference)."""
    link_rad: np.ndarray
    """True link angle θ_l at the tick [rad]."""
    controls_in_effect: np.ndarray
    """The motor-side controls (r, ṙ, u_ff) the drivers use at the tick, shape
    (3, n_sim, n_joint) (:meth:`~rh2_sim.bus.CommandBuffer.in_effect`; valid until the next
    :meth:`send`)."""
    sample_valid: np.ndarray
    """False where the controller got no valid encoder sample this tick."""
    command_delivered: np.ndarray
    """False where this tick's command frame was lost (the driver kept the previous one)."""
    diverged: np.ndarray
    """Drives flagged as runaway so far (boolean, (n_sim, n_joint))."""

    def __init__(self, plant: Plant, controller: JointController, reference: ReferenceSignal,
                 timing: BusTiming, noise: Callable[[np.ndarray], np.ndarray], *,
                 load: LoadSignal | None = None,
                 raise_on_divergence: bool = True,
                 fault_rng: np.random.Generator | None = None,
                 pushes: PushSchedule | None = None,
                 before_control: Callable[[int, ClosedLoopStepper], None] | None = None):
        if not plant.closed_loop:
            raise ConfigError("the closed loop needs a plant built with closed_loop=True")
        if abs(plant.model.opt.timestep - timing.physics_step_s) > 1e-15:
            raise ConfigError("bus timing and plant use different physics steps")
        self.plant, self.controller, self.reference = plant, controller, reference
        self.timing, self.noise, self.load = timing, noise, load
        if pushes is not None and load is not None:
            raise ConfigError("the closed loop applies a load signal or pushes, not both")
        self.pushes = pushes
        self.before_control = before_control
        self.raise_on_divergence = raise_on_divergence
        self._fault_rng = fault_rng
        self.shape = plant.shape
        self.cycle_steps = timing.cycle_steps
        self.physics_step_s = timing.physics_step_s
        self.cycle_s = timing.cycle_s
        # arrays, or floats where every drive has the same delays and the reference
        # answers float instants (_scalar_instants)
        self._t_sc: Any = timing.sensor_delay_s
        self._t_ca: Any = timing.actuator_delay_s
        if _scalar_instants(reference, plant.shape, self._t_sc, self._t_ca):
            self._t_sc, self._t_ca = float(self._t_sc.flat[0]), float(self._t_ca.flat[0])
        self.faults: FaultInjector | None = None

    def ticks_in(self, duration_s: float) -> int:
        """Number of control ticks in ``duration_s`` [s] (rounded)."""
        return int(round(duration_s / self.cycle_s))

    def reset(self, initial_qpos: np.ndarray | None = None) -> None:
        """Rest at θ_d(0): plant, controller, bus buffers, fault draws, divergence flags.
        ``initial_qpos`` sets the full configuration first (free-floating robots)."""
        plant, shape, timing = self.plant, self.shape, self.timing
        zeros = np.zeros(shape)
        plant.reset(self.reference(zeros).position_rad, qpos=initial_qpos)
        self.controller.reset(shape, timing.cycle_s)
        self.commands = CommandBuffer(timing, plant.command_triplets())
        plant.driver_commands = self.commands  # read only with a quantised motor encoder
        self.faults = None
        if timing.has_faults:
            rng = np.random.default_rng(0) if self._fault_rng is None else self._fault_rng
            self.faults = FaultInjector(timing, shape, rng)
        self.sample_valid = np.ones(shape, dtype=bool)
        self.command_delivered = np.ones(shape, dtype=bool)
        self.diverged = np.zeros(shape, dtype=bool)
        self.setpoint = np.empty((3, *shape))
        # compiled fast paths (the same numbers; None: the Python calls): the controller
        # writing its command into self.setpoint, the drivers' controls from it
        self._step_into = getattr(self.controller, "step_into", None)
        self._command_writer = (plant.command_writer(self.setpoint) if self.faults is None
                                else None)
        self._link_reader = plant.link_reader(RUNAWAY_LINK_RAD, RUNAWAY_LINK_RAD_S)
        self._bad_qacc = plant.data.warning[_BAD_QACC]  # a live view of MjData's counter
        self._resets = int(self._bad_qacc.number)
        self._law: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None
        self._law_open = False
        self._step = 0
        self.t_s = 0.0

    def tick(self, k: int) -> None:
        """Tick ``k``: :meth:`send`, then :meth:`advance` to tick k + 1."""
        self.send(k)
        self.advance()

    def send(self, k: int) -> None:
        """At t_k: sense through the bus, run the controller, send its command, note the
        command in effect; check for runaways. The physics does not move."""
        plant, faults, parts = self.plant, self.faults, self.setpoint
        step = k * self.cycle_steps
        t = step * self.physics_step_s
        self._step, self.t_s = step, t
        if faults is None:
            encoder = self.noise(plant.encoder())
        else:
            encoder = self.noise(plant.encoder_delayed(faults.extra_sensor_steps()))
            self.sample_valid = faults.sensor_valid(t)
        self.encoder_rad = encoder
        if self.before_control is not None:  # sees this tick's readings, may change the
            self.before_control(k, self)     # reference (a balance stabilizer)
        reference = self.reference
        obs = Observation(t, encoder, self.sample_valid, reference(t - self._t_sc),
                          reference(t + self._t_ca))
        step_into = self._step_into  # a compiled controller writes into parts itself
        if step_into is None or not step_into(obs, parts):
            cmd = self.controller.step(obs)
            parts[0] = cmd.position_rad
            parts[1] = cmd.velocity_rad_s
            parts[2] = cmd.acceleration_rad_s2
        if not _all_finite(parts):
            self._replace_bad_command(obs, t)
        writer = self._command_writer
        if writer is not None:  # set_command compiled, reading parts (no faults)
            writer.write()
            self.commands.push(step, writer.triplets)
        elif faults is None:
            plant.set_command(parts[0], parts[1], parts[2])
            self.commands.push(step, plant.command_triplets())
        else:
            previous = plant.command_triplets()
            plant.set_command(parts[0], parts[1], parts[2])
            self.command_delivered = ~faults.command_lost()
            plant.restore_commands(previous, ~self.command_delivered)
            self.commands.push(step, plant.command_triplets())
        reader = self._link_reader
        if reader is not None:  # θ_l and the runaway test in one compiled call
            calm = reader.read()
            self.link_rad = link = reader.link.copy()
        else:
            self.link_rad = link = plant.link_position()
        self.controls_in_effect = self.commands.in_effect(step)
        self._law = None  # the drivers' law at this tick, evaluated when first read
        self._law_open = True
        velocity = None
        if reader is None:
            velocity = plant.link_velocity()
            # |x| <= limit is False for NaN too: one reduction per quantity covers both
            calm = _max_abs(link) <= RUNAWAY_LINK_RAD and _max_abs(velocity) <= RUNAWAY_LINK_RAD_S
        if not calm:
            if velocity is None:
                velocity = plant.link_velocity()
            for values, limit, quantity, unit in (
                    (link, RUNAWAY_LINK_RAD, "link angle θ_l", "rad"),
                    (velocity, RUNAWAY_LINK_RAD_S, "link velocity ω_l", "rad/s")):
                bad = _runaway(values, limit, quantity, unit, t, self.raise_on_divergence)
                if bad is not None:
                    self.diverged |= bad

    @property
    def voltage_demand(self) -> np.ndarray:
        """The drivers' voltage demand before the clamp at the tick [V, MuJoCo side]
        (:meth:`~rh2_sim.plant.Plant.driver_voltage_demand` for
        :attr:`controls_in_effect`)."""
        return self._driver_law()[0]

    @property
    def voltage_modulation(self) -> np.ndarray:
        """u_m after the clamp at the tick [-]."""
        return self._driver_law()[1]

    @property
    def saturated(self) -> np.ndarray:
        """True where the driver's voltage is clamped at the tick."""
        return self._driver_law()[2]

    def _driver_law(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(demand, u_m, clamped) of this tick, evaluated at the first read between
        :meth:`send` and :meth:`advance` (the state is then the tick's): nothing in the
        loop needs them, so a tick whose recorders do not read them does not pay for them
        (the joint recorder evaluates the law once over all ticks,
        :class:`~rh2_sim.simulation.recorders.JointRecorder`)."""
        law = self._law
        if law is None:
            if not self._law_open:
                raise RuntimeError("the drivers' law of a tick is read between the "
                                   "stepper's send and advance")
            demand = self.plant.driver_voltage_demand(self.controls_in_effect)
            law = self._law = (demand, *self.plant.driver_modulation(demand))
        return law

    def _replace_bad_command(self, obs: Observation, t: float) -> None:
        """A non-finite set-point: raise, or flag the drive and hold the reference there."""
        parts = self.setpoint
        bad_cmd = ~np.all(np.isfinite(parts), axis=0)
        i, j = np.argwhere(bad_cmd)[0]
        if self.raise_on_divergence:
            raise DivergenceError(
                f"controller {getattr(self.controller, 'name', '?')!r} diverged at "
                f"t = {t:.4f} s: drive ({i}, {j}) set-point is not finite",
                time_s=t, where=f"drive ({i}, {j})")
        self.diverged |= bad_cmd
        parts[:] = np.where(bad_cmd, 0.0, parts)
        parts[0] = np.where(bad_cmd, obs.ref_actuated.position_rad, parts[0])

    def advance(self) -> None:
        """Step the physics over the control period after the last :meth:`send` (with the
        load signal's torque at every physics step, if any, or the pushes' forces at their
        exact physics steps, :class:`~rh2_sim.simulation.pushes.PushSchedule`); flag a
        MuJoCo reset."""
        plant, cyc, step = self.plant, self.cycle_steps, self._step
        self._law_open = False
        pushes = self.pushes
        if pushes is not None and pushes.touches(step, cyc):
            pushes.step(plant, step, cyc)
        elif self.load is None:
            plant.step(cyc)
        else:
            plant.step_with_load(self.load((step + np.arange(cyc)) * self.physics_step_s))
        if self._bad_qacc.number > self._resets:
            self._resets = _check_mujoco_reset(plant, self._resets,
                                               self.t_s + cyc * self.physics_step_s,
                                               self.raise_on_divergence)
            self.diverged[:] = True
