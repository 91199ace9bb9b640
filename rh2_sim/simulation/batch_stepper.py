"""Many closed loops advanced together: one :class:`~rh2_sim.plant.Plant` (one MuJoCo model
and data) per member, the bus, the controller and the drivers' voltage law vectorised over
``(n_member, n_joint)``.

The single-loop :class:`~rh2_sim.simulation.stepper.ClosedLoopStepper` runs one plant whose
rows share a model (the fixture's copies, one walk's 12 joints). Walks that differ in their
plant (drawn springs, friction, payloads, floors) need one model each; this stepper gathers
each member's 1 × n_joint readings into one ``(n_member, n_joint)`` array per tick, runs
the controller, the command buffer and the voltage law once for all of them, writes each
member's controls back, and steps every member's physics over the control period on
``threads`` native threads (``mj_step(m, d, n)`` releases the GIL; each thread steps a
contiguous chunk of members).

Bit identity: every per-tick operation is element-wise (or a copy), so member i's numbers
are those of the single-loop stepper on its plant alone; the reference is evaluated once
per distinct sensor (actuator) delay, at the one instant the single loop evaluates it for
that delay (:class:`~rh2_sim.walk.reference.PlanReference` has a faster, differently
rounded path for one instant), and the encoder noise of member i comes from its own
generator, drawing the single loop's blocks (:class:`~rh2_sim.bus.PerRowNoise`).

Compiled path (:mod:`rh2_sim.simulation.native_batch`, where a C compiler is found): each
thread writes its chunk of members' controls (the tick's, computed by :meth:`send`; a
member stopped before :meth:`advance` gets them in :meth:`stop`), steps them, gathers
their readings into the stacked arrays and records their attached body recorders
(:meth:`attach_bodies`) in one C call with the GIL released, so the per-member work runs
in the threads rather than on the main thread between ticks; a member pushed during the
period is stepped by its :class:`~rh2_sim.simulation.pushes.PushSchedule` (Python) and
then gathered by the same C code. The same numbers as the Python path
(tests/simulation/test_native_batch.py).

Members that are :meth:`stop`\\ ped keep their last state and readings, are neither
gathered, written nor stepped, and cost nothing but their rows of the controller's
vectorised arithmetic.
"""

from __future__ import annotations

import ctypes
from collections.abc import Callable, Sequence
from concurrent.futures import ThreadPoolExecutor

import mujoco
import numpy as np

from rh2_sim.bus import BusTiming, CommandBuffer
from rh2_sim.control.base import JointController, Observation, Reference
from rh2_sim.errors import ConfigError
from rh2_sim.plant.driver_law import DriverLaw
from rh2_sim.plant.plant import Plant
from rh2_sim.simulation import native_batch
from rh2_sim.simulation.pushes import PushSchedule
from rh2_sim.simulation.signals import ReferenceSignal
from rh2_sim.simulation.stepper import (
    _BAD_QACC,
    RUNAWAY_LINK_RAD,
    RUNAWAY_LINK_RAD_S,
)

__all__ = ["BatchStepper", "MemberView"]


class MemberView:
    """Member ``index`` of a :class:`BatchStepper` seen as a single-loop stepper by the
    recorders that read only the member's model and data (``plant``, ``shape``, ``t_s``,
    ``cycle_s``), e.g. :class:`rh2_sim.walk.bodies.BodyRecorder`."""

    def __init__(self, batch: BatchStepper, index: int):
        self.batch, self.index = batch, index
        self.plant = batch.plants[index]
        self.shape = self.plant.shape
        self.cycle_s = batch.cycle_s
        self.reference = batch.reference

    @property
    def t_s(self) -> float:
        return self.batch.t_s


def _touches(schedule: PushSchedule | None, step: int, cyc: int) -> bool:
    """Whether ``schedule`` pushes during the ``cyc`` physics steps from ``step``."""
    return schedule is not None and schedule.touches(step, cyc)


def _stacked(plants: Sequence[Plant], attr: str) -> np.ndarray:
    return np.concatenate([getattr(p, attr) for p in plants], axis=0)


class BatchStepper:
    """``plants`` (each laid out (1, n_joint), same joint order) + one bus per member + one
    controller over all members, advanced one control tick at a time (:meth:`send`, then
    :meth:`advance`, as :class:`~rh2_sim.simulation.stepper.ClosedLoopStepper`; the
    attributes below are the tick's, shape (n_member, n_joint)).

    Args:
        plants: one closed-loop plant per member.
        controller: vectorised over the members' rows (reset with (n_member, n_joint)).
        reference: the reference every member tracks (one plan).
        timing: the members' bus timing, one row per member
            (:meth:`BusTiming.build` with one ``BusParams`` per member); no faults.
        noise: encoder noise over (n_member, n_joint), one generator per member.
        pushes: per member, its push schedule or None.
        threads: native threads stepping the physics (1: the calling thread alone).

    Divergence is flagged (``diverged``), never raised, as in a walk.
    """

    def __init__(self, plants: Sequence[Plant], controller: JointController,
                 reference: ReferenceSignal, timing: BusTiming,
                 noise: Callable[[np.ndarray], np.ndarray], *,
                 pushes: Sequence[PushSchedule | None] | None = None, threads: int = 1):
        self.plants = tuple(plants)
        n = len(self.plants)
        if n < 1:
            raise ConfigError("a batch needs at least one member")
        shapes = {p.shape for p in self.plants}
        if shapes != {(1, self.plants[0].shape[1])}:
            raise ConfigError(f"every member's plant must be laid out (1, n_joint); got "
                              f"{sorted(shapes)}")
        if not all(p.closed_loop for p in self.plants):
            raise ConfigError("the closed loop needs plants built with closed_loop=True")
        if any(abs(p.model.opt.timestep - timing.physics_step_s) > 1e-15 for p in self.plants):
            raise ConfigError("bus timing and plants use different physics steps")
        if timing.has_faults:
            raise ConfigError("the batched closed loop does not simulate bus faults; run "
                              "such walks one at a time")
        if not all(p.plain_drives for p in self.plants):
            raise ConfigError("the batched closed loop does not simulate winding temperature, "
                              "load-dependent friction or quantised encoders; run such walks "
                              "one at a time (rh2-sim walk)")
        if isinstance(threads, bool) or not isinstance(threads, int) or threads < 1:
            raise ConfigError(f"threads = {threads!r} is invalid; allowed: an integer >= 1")
        self.n_member = n
        self.shape = (n, self.plants[0].shape[1])
        if timing.sensor_delay_steps.shape != self.shape:
            raise ConfigError(f"bus timing has shape {timing.sensor_delay_steps.shape}, "
                              f"the batch {self.shape}")
        self.controller, self.reference, self.timing, self.noise = (controller, reference,
                                                                    timing, noise)
        self.pushes = tuple(pushes) if pushes is not None else (None,) * n
        if len(self.pushes) != n:
            raise ConfigError("one push schedule (or None) per member")
        self.threads = threads
        self.cycle_steps = timing.cycle_steps
        self.physics_step_s = timing.physics_step_s
        self.cycle_s = timing.cycle_s
        ps = self.plants
        self.law = DriverLaw.stack([p.law for p in ps])
        """The members' drivers' law, rows stacked (:mod:`rh2_sim.plant.driver_law`)."""
        self.gear_ratio = self.law.gear_ratio
        self.voltage_limit = self.law.voltage_limit
        self._scale, self._stiffness = _stacked(ps, "scale"), _stacked(ps, "stiffness")
        # per member: one gather of qpos, qvel, act, ten_length, (sensordata) per tick
        nj = self.shape[1]
        self._qpos_idx = [np.concatenate([p.link_qpos[0], p.rotor_qpos[0]]) for p in ps]
        self._qvel_idx = [np.concatenate([p.link_dof[0], p.rotor_dof[0]]) for p in ps]
        self._act_idx = [np.concatenate([p.current_adr[0], np.maximum(p.integrator_adr[0], 0)])
                         for p in ps]
        self._sensor = [p._encoder_source != "state" for p in ps]
        if any(p._encoder_source == "mixed" for p in ps):
            raise ConfigError("the batched closed loop needs every joint's encoder delayed "
                              "alike (all or none)")
        self._nj = nj
        # the reference's instants: one group of members per distinct delay
        self._sc_groups = self._groups(timing.sensor_delay_s)
        self._ca_groups = self._groups(timing.actuator_delay_s)
        self._pool = ThreadPoolExecutor(threads - 1) if threads > 1 else None
        self._native = native_batch.library()
        """The compiled per-member work, or None (the Python path)."""
        self._bodies_native: list[native_batch.BodiesStruct | None] = [None] * n
        self._pushed_members = [i for i, p in enumerate(self.pushes) if p is not None]
        self._fresh = False
        """True when :meth:`advance` gathered the readings already (compiled path)."""
        self._triplets: np.ndarray | None = None
        """The tick's control triplets (3, n_member, n_joint) :meth:`advance` writes into the
        members' controls (compiled path; None once written)."""

    @staticmethod
    def _groups(delay_s: np.ndarray) -> list[tuple[np.ndarray, np.ndarray]]:
        """(delay row (1, n_joint) [s], members having it) per distinct row."""
        rows, inverse = np.unique(delay_s, axis=0, return_inverse=True)
        return [(rows[g][None, :], np.flatnonzero(inverse.reshape(-1) == g))
                for g in range(len(rows))]

    def close(self) -> None:
        """End the stepping threads."""
        if self._pool is not None:
            self._pool.shutdown()
            self._pool = None

    def ticks_in(self, duration_s: float) -> int:
        """Number of control ticks in ``duration_s`` [s] (rounded)."""
        return int(round(duration_s / self.cycle_s))

    # -- state -------------------------------------------------------------------------------
    def reset(self, initial_qpos: Sequence[np.ndarray | None] | None = None) -> None:
        """Every member at rest at θ_d(0) (``initial_qpos[i]``: member i's full
        configuration first), as :meth:`ClosedLoopStepper.reset` does for one."""
        shape, n = self.shape, self.n_member
        qpos = list(initial_qpos) if initial_qpos is not None else [None] * n
        start = self.reference(np.zeros((1, shape[1]))).position_rad
        for p, q in zip(self.plants, qpos, strict=True):
            p.reset(start, qpos=q)
        self.controller.reset(shape, self.timing.cycle_s)
        self.commands = CommandBuffer(self.timing, np.concatenate(
            [p.command_triplets() for p in self.plants], axis=1))
        self.sample_valid = np.ones(shape, dtype=bool)
        self.command_delivered = np.ones(shape, dtype=bool)
        self.diverged = np.zeros(shape, dtype=bool)
        self.active = np.ones(n, dtype=bool)
        self.active_members = list(range(n))
        self.setpoint = np.empty((3, *shape))
        self._qpos = np.empty((n, 2 * shape[1]))
        self._qvel = np.empty((n, 2 * shape[1]))
        self._act = np.empty((n, 2 * shape[1]))
        self._tendon = np.empty(shape)
        self._encoder = np.empty(shape)
        self._resets = np.array([int(p.data.warning[_BAD_QACC].number) for p in self.plants],
                                dtype=np.int64)
        self._warnings = self._resets.copy()
        self._active_idx = np.arange(n, dtype=np.int64)
        self._active_address = self._active_idx.ctypes.data
        self._step = 0
        self.t_s = 0.0
        self._gather(range(n))
        self._fresh, self._triplets = False, None
        if self._native is not None:
            self._build_native()

    def _build_native(self) -> None:
        """Each member's C view (:class:`native_batch.MemberStruct`) of its model, data,
        indices and rows of the stacked arrays."""
        keep = []

        def index(a) -> int:
            a = np.ascontiguousarray(np.reshape(a, -1), dtype=np.int64)
            keep.append(a)
            return a.ctypes.data

        structs = []
        for i, p in enumerate(self.plants):
            s = native_batch.MemberStruct()
            s.m, s.d, s.index, s.nj = p.model._address, p.data._address, i, self._nj
            s.ctrl_idx = index(p._triplet_adr[:, 0])
            s.qpos_idx, s.qvel_idx = index(self._qpos_idx[i]), index(self._qvel_idx[i])
            s.act_idx, s.ten_idx = index(self._act_idx[i]), index(p.tendon[0])
            s.sensor_idx = index(p.link_sensor_adr[0]) if self._sensor[i] else None
            s.qpos, s.qvel, s.act = (a[i].ctypes.data for a in (self._qpos, self._qvel,
                                                                self._act))
            s.ten, s.enc = self._tendon[i].ctypes.data, self._encoder[i].ctypes.data
            s.warnings = self._warnings[i:i + 1].ctypes.data
            bodies = self._bodies_native[i]
            s.bodies = None if bodies is None else ctypes.addressof(bodies)
            structs.append(s)
        self._member_structs, self._native_keep = structs, keep
        self._member_ptrs = np.array([ctypes.addressof(s) for s in structs], dtype=np.uint64)
        self._ptrs_address = self._member_ptrs.ctypes.data
        self._triplet_buf = np.empty((3, *self.shape))
        """The tick's control triplets, written by :meth:`send` (compiled path)."""
        self._triplet_address = self._triplet_buf.ctypes.data

    def attach_bodies(self, member: int, bodies: native_batch.BodiesStruct) -> None:
        """Let the stepping threads record ``member``'s body recorder (its C view, from
        :class:`rh2_sim.walk.bodies.BodyRecorder`) right after each of its physics steps,
        at the tick the step reaches (compiled path only; the recorder's own
        ``record`` then only completes the tick)."""
        self._bodies_native[member] = bodies
        structs = getattr(self, "_member_structs", None)
        if structs is not None:
            structs[member].bodies = ctypes.addressof(bodies)

    def stop(self, members: Sequence[int]) -> None:
        """Stop ``members``: from now on they keep their state and last readings."""
        if self._triplets is not None:  # the tick's controls not yet written (compiled path)
            for i in members:
                if self.active[i]:
                    self._write_controls(int(i), self._triplets)
        self.active[list(members)] = False
        self.active_members = [int(i) for i in np.flatnonzero(self.active)]
        self._active_idx = np.array(self.active_members, dtype=np.int64)
        self._active_address = self._active_idx.ctypes.data

    # -- readings ----------------------------------------------------------------------------
    def _gather(self, members) -> None:
        """Copy each listed member's state into the batch arrays."""
        qpos, qvel, act, ten, enc = self._qpos, self._qvel, self._act, self._tendon, \
            self._encoder
        for i in members:
            p = self.plants[i]
            d = p.data
            np.take(d.qpos, self._qpos_idx[i], out=qpos[i])
            np.take(d.qvel, self._qvel_idx[i], out=qvel[i])
            np.take(d.act, self._act_idx[i], out=act[i])
            np.take(d.ten_length, p.tendon[0], out=ten[i])
            if self._sensor[i]:
                np.take(d.sensordata, p.link_sensor_adr[0], out=enc[i])
            else:
                enc[i] = qpos[i, :self._nj]
        self._publish()

    def _publish(self) -> None:
        """The tick's readings from the stacked arrays (after a gather)."""
        nj, qpos, qvel = self._nj, self._qpos, self._qvel
        self.link_rad = qpos[:, :nj].copy()
        self._motor = qpos[:, nj:]
        self._link_velocity = qvel[:, :nj]
        self._motor_velocity = qvel[:, nj:]

    def motor_position(self) -> np.ndarray:
        """θ_m at the tick [rad, motor side]."""
        return self._motor

    def current_a(self) -> np.ndarray:
        """Armature current at the tick [A]."""
        return self._act[:, :self._nj] / self._scale

    def spring_torque_nm(self) -> np.ndarray:
        """τ_fl = c (θ_m/N − θ_l) at the tick [N·m]."""
        return self._stiffness * self._tendon

    def _reference_at(self, t: float, groups) -> Reference:
        """The reference at t − delay per member group, laid out (n_member, n_joint)."""
        if len(groups) == 1:
            delay, _ = groups[0]
            ref = self.reference(t + delay)
            return Reference(*(np.broadcast_to(a, self.shape) for a in
                               (ref.position_rad, ref.velocity_rad_s, ref.acceleration_rad_s2)))
        out = [np.empty(self.shape) for _ in range(3)]
        for delay, members in groups:
            ref = self.reference(t + delay)
            for o, a in zip(out, (ref.position_rad, ref.velocity_rad_s,
                                  ref.acceleration_rad_s2), strict=True):
                o[members] = a
        return Reference(*out)

    # -- one tick ----------------------------------------------------------------------------
    def send(self, k: int) -> None:
        """At t_k: sense, control, send, evaluate the voltage law (the physics stays)."""
        step = k * self.cycle_steps
        t = step * self.physics_step_s
        self._step, self.t_s = step, t
        if k > 0:
            if self._fresh:  # gathered by the stepping threads
                self._publish()
            else:
                self._gather(self.active_members)
        self._fresh = False
        encoder = self.encoder_rad = self.noise(self._encoder)
        obs = Observation(t, encoder, self.sample_valid,
                          self._reference_at(t, [(-d, m) for d, m in self._sc_groups]),
                          self._reference_at(t, self._ca_groups))
        cmd = self.controller.step(obs)
        parts = self.setpoint
        parts[0] = cmd.position_rad
        parts[1] = cmd.velocity_rad_s
        parts[2] = cmd.acceleration_rad_s2
        if not np.isfinite(parts).all():
            bad = ~np.all(np.isfinite(parts), axis=0)
            self.diverged |= bad
            parts[:] = np.where(bad, 0.0, parts)
            parts[0] = np.where(bad, obs.ref_actuated.position_rad, parts[0])
        law = self.law
        if self._native is not None:  # written by the stepping threads (advance, stop)
            triplets = self._triplets = np.stack(law.controls(parts[0], parts[1], parts[2]),
                                                 out=self._triplet_buf)
        else:
            triplets = np.stack(law.controls(parts[0], parts[1], parts[2]))
            for i in self.active_members:
                self._write_controls(i, triplets)
        self.commands.push(step, triplets)
        demand = self.voltage_demand = law.voltage_demand(
            self.commands.in_effect(step), self._motor, self._motor_velocity,
            law.integrator(self._act[:, self._nj:]))
        self.voltage_modulation, self.saturated = law.modulation(demand)
        for values, limit in ((self.link_rad, RUNAWAY_LINK_RAD),
                              (self._link_velocity, RUNAWAY_LINK_RAD_S)):
            if not np.abs(values).max() <= limit:
                self.diverged |= ~np.isfinite(values) | (np.abs(values) > limit)

    def _write_controls(self, i: int, triplets: np.ndarray) -> None:
        p = self.plants[i]
        p.data.ctrl[p._triplet_adr[:, 0]] = triplets[:, i]

    def _step_members(self, members: Sequence[int]) -> None:
        cyc, step = self.cycle_steps, self._step
        for i in members:
            p, pushes = self.plants[i], self.pushes[i]
            if pushes is not None and pushes.touches(step, cyc):
                pushes.step(p, step, cyc)
            else:
                mujoco.mj_step(p.model, p.data, cyc)

    def _native_run(self, a: int, b: int, cyc: int, tick: int) -> None:
        """The compiled path's work of one thread: active members ``a`` to ``b`` (positions in
        :attr:`active_members`) get their controls, step ``cyc`` physics steps and are
        gathered (and body-recorded at ``tick``), in one C call."""
        lib = self._native
        assert lib is not None
        lib.advance(lib.mj_step, self._ptrs_address, self._active_address + 8 * a, b - a,
                    cyc, tick, None if self._triplets is None else self._triplet_address,
                    self.n_member)

    def _native_chunk(self, members: np.ndarray, pushed: Sequence[int], tick: int) -> None:
        """As :meth:`_native_run` for the ``members`` (ids) of a chunk during a push window:
        the ``pushed`` members get their controls written and their physics stepped by their
        push schedules (Python), then are gathered by the C code."""
        lib, cyc, step = self._native, self.cycle_steps, self._step
        assert lib is not None
        triplets = self._triplets
        address = None if triplets is None else self._triplet_address
        for i in pushed:
            if triplets is not None:
                self._write_controls(i, triplets)
            schedule = self.pushes[i]
            assert schedule is not None
            schedule.step(self.plants[i], step, cyc)
            one = np.array([i], dtype=np.int64)
            lib.advance(lib.mj_step, self._ptrs_address, one.ctypes.data, 1, 0, tick, None,
                        self.n_member)
        lib.advance(lib.mj_step, self._ptrs_address, members.ctypes.data, members.size, cyc,
                    tick, address, self.n_member)

    def _submit(self, fn, *args):
        """``fn(*args)`` on the stepping threads (there are some when this is called)."""
        assert self._pool is not None
        return self._pool.submit(fn, *args)

    def _advance_native(self) -> None:
        count = self._active_idx.size
        cyc, step = self.cycle_steps, self._step
        tick = step // cyc + 1
        pushed = [i for i in self._pushed_members
                  if self.active[i] and _touches(self.pushes[i], step, cyc)]
        n = 1 if self._pool is None else max(1, min(self.threads, count))
        bounds = [round(j * count / n) for j in range(n + 1)]
        if not pushed:
            futures = [self._submit(self._native_run, bounds[j], bounds[j + 1], cyc, tick)
                       for j in range(1, n)]
            self._native_run(bounds[0], bounds[1], cyc, tick)
        else:
            jobs = []
            for a, b in zip(bounds[:-1], bounds[1:], strict=True):
                chunk = [int(i) for i in self._active_idx[a:b]]
                jobs.append((np.array([i for i in chunk if i not in pushed], dtype=np.int64),
                             [i for i in chunk if i in pushed], tick))
            futures = [self._submit(self._native_chunk, *job) for job in jobs[1:]]
            self._native_chunk(*jobs[0])
        for f in futures:
            f.result()
        self._triplets = None
        if (self._warnings > self._resets).any():  # only the stepped members' counts move
            for i in np.flatnonzero(self._warnings > self._resets):
                self._resets[i] = self._warnings[i]
                self.diverged[i] = True
        self._fresh = True

    def advance(self) -> None:
        """Step every active member's physics over the control period (on the threads);
        flag a member whose MuJoCo data was reset (a divergence) in every joint."""
        if self._native is not None:
            self._advance_native()
            return
        members = self.active_members
        pool = self._pool
        if pool is None or len(members) < 2:
            self._step_members(members)
        else:
            n = min(self.threads, len(members))
            bounds = [round(j * len(members) / n) for j in range(n + 1)]
            chunks = [members[a:b] for a, b in zip(bounds[:-1], bounds[1:], strict=True)]
            futures = [pool.submit(self._step_members, c) for c in chunks[1:]]
            self._step_members(chunks[0])
            for f in futures:
                f.result()
        for i in members:
            number = self.plants[i].data.warning[_BAD_QACC].number
            if number > self._resets[i]:
                self._resets[i] = int(number)
                self.diverged[i] = True
