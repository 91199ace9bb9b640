"""Runtime view of a compiled model with joint drives, laid out as ``(n_sim, n_joint)``.

One :class:`Plant` serves the one-joint fixture (n_sim copies of one joint in one model, all
stepped together) and the humanoid legs (1 × 12). It converts the controllers' joint-side
set-points to the drivers' motor-side controls and reads back the quantities the loop and the
recorder need; it knows nothing about controllers.
"""

from __future__ import annotations

import functools
from collections.abc import Sequence
from typing import Any

import mujoco
import numpy as np

from rh2_sim.errors import ConfigError
from rh2_sim.params.encoder import quantise_rad
from rh2_sim.plant import native_command
from rh2_sim.plant.drive import DriveElements
from rh2_sim.plant.driver_law import DriverLaw
from rh2_sim.plant.indexing import as_slice as _as_slice
from rh2_sim.plant.native import StepKernel, kernel
from rh2_sim.plant.thermal import HousingNodes, has_thermal

__all__ = ["Plant"]


def _beyond_play(stretch: np.ndarray, low: np.ndarray, high: np.ndarray) -> np.ndarray:
    """The part of ``stretch`` outside the dead band [low, high] (0 inside)."""
    return stretch - np.minimum(np.maximum(stretch, low), high)


def _intp(index: np.ndarray) -> np.ndarray:
    return np.asarray(index, dtype=np.intp)


def _ids(model: mujoco.MjModel, objtype: mujoco.mjtObj, names: np.ndarray) -> np.ndarray:
    return np.vectorize(lambda n: mujoco.mj_name2id(model, objtype, n), otypes=[int])(names)


class Plant:
    """A compiled model plus the index arrays of its drives.

    Args:
        model: compiled model containing the drives.
        drives: the drives' element names, shape ``(n_sim, n_joint)`` as a nested sequence.
        gear_ratio: N per drive, shape ``(n_sim, n_joint)``.

    The plant owns ``data.qfrc_applied``: the rotors carry the constant −ΔC_t of Eq. 6 and
    the links the load torque −τ_l of :meth:`set_load` (Eq. 7); both are generalized forces,
    not actuators (an actuator per drive for each cost 15–20 % of the fixture's step).
    With a load-dependent friction (a drive's μ > 0) it also owns the rotors'
    ``model.dof_frictionloss``: C_t + μ |τ_fl| / (α_m N), set before every physics step.
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        drives: Sequence[Sequence[DriveElements]],
        gear_ratio: np.ndarray,
    ):
        self.model = model
        self.data = mujoco.MjData(model)
        self.drives = tuple(tuple(row) for row in drives)
        self.shape = (len(self.drives), len(self.drives[0]))
        grid = np.empty(self.shape, dtype=object)
        for i, row in enumerate(self.drives):
            for j, el in enumerate(row):
                grid[i, j] = el
        name = np.vectorize(lambda el, attr: getattr(el, attr), otypes=[object])
        m = model
        link_j = _ids(m, mujoco.mjtObj.mjOBJ_JOINT, name(grid, "link_joint"))
        rotor_j = _ids(m, mujoco.mjtObj.mjOBJ_JOINT, name(grid, "rotor_joint"))
        motor_a = _ids(m, mujoco.mjtObj.mjOBJ_ACTUATOR, name(grid, "motor_actuator"))
        sens = _ids(m, mujoco.mjtObj.mjOBJ_SENSOR, name(grid, "link_sensor"))
        # index arrays as intp: numpy indexes with them ≈ 3× faster than with MuJoCo's int32
        self.link_qpos = _intp(m.jnt_qposadr[link_j])
        self.link_dof = _intp(m.jnt_dofadr[link_j])
        self.rotor_qpos = _intp(m.jnt_qposadr[rotor_j])
        self.rotor_dof = _intp(m.jnt_dofadr[rotor_j])
        self.motor_actuator = motor_a
        self.ctrl_adr = _intp(m.actuator_ctrladr[motor_a])
        # dcmotor activations: [integrator (if the driver has K_I), winding temperature
        # (if thermal), current]
        actnum = m.actuator_actnum[motor_a]
        thermal = has_thermal(m, motor_a)
        self.current_adr = _intp(m.actuator_actadr[motor_a] + actnum - 1)
        self.integrator_adr = _intp(np.where(actnum - thermal > 1, m.actuator_actadr[motor_a],
                                             -1))
        self._has_integrator = self.integrator_adr >= 0
        self.link_sensor_adr = _intp(m.sensor_adr[sens])
        self.link_sensor_id = sens
        self.sensor_delay_steps = np.vectorize(lambda el: el.sensor_delay_steps, otypes=[int])(grid)
        self._encoder_from_state = self.sensor_delay_steps == 0
        # hot-path shortcuts (same values as the general expressions)
        self._encoder_source = ("state" if self._encoder_from_state.all() else
                                "sensor" if not self._encoder_from_state.any() else "mixed")
        self._triplet_adr = np.stack([self.ctrl_adr, self.ctrl_adr + 1, self.ctrl_adr + 2])
        self._ctrl_index = tuple(_as_slice(a) for a in self._triplet_adr)
        """Where :meth:`set_command` writes r, ṙ, u_ff in ``ctrl`` (flat order; slices when
        evenly spaced: a write through a slice skips numpy's fancy indexing)."""
        self.closed_loop = bool(grid.flat[0].closed_loop)
        maps = name(grid, "motor_map")
        get = np.vectorize(lambda mm, attr: getattr(mm, attr), otypes=[float])
        self.scale = get(maps, "scale")
        self.motor_constant = get(maps, "motor_constant")
        self.kp, self.ki, self.kd = get(maps, "kp"), get(maps, "ki"), get(maps, "kd")
        self.ff_accel_gain = get(maps, "ff_accel_gain")
        self.ff_velocity_gain = get(maps, "ff_velocity_gain")
        self.voltage_limit = get(maps, "voltage_limit")
        self.supply_scaled = get(maps, "supply_scaled")
        tendon = _ids(m, mujoco.mjtObj.mjOBJ_TENDON, name(grid, "spring_tendon"))
        self.tendon = tendon = _intp(tendon)
        self.stiffness = m.tendon_stiffness[tendon]
        self.resistance = m.actuator_gainprm[motor_a, 0]
        self._r_over_k = self.resistance / self.motor_constant
        self._neg_voltage_limit = -self.voltage_limit
        self.gear_ratio = np.asarray(gear_ratio, dtype=float).reshape(self.shape)
        self.coulomb_asymmetry_nm = np.vectorize(lambda el: el.coulomb_asymmetry_nm,
                                                 otypes=[float])(grid)
        self._load_index = _as_slice(self.link_dof)
        # encoder quantisation (0: ideal; then nothing below runs and readings are unchanged)
        step_of = np.vectorize(lambda el, attr: getattr(el, attr), otypes=[float])
        self.link_encoder_step_rad = step_of(grid, "link_encoder_step_rad")
        self.motor_encoder_step_rad = step_of(grid, "motor_encoder_step_rad")
        self._link_quantised = bool(self.link_encoder_step_rad.any())
        self._link_all_quantised = bool(np.all(self.link_encoder_step_rad > 0))
        """Every link encoder quantised: :meth:`encoder` computes q(θ) without
        :func:`quantise_rad`'s masks (the same operations where Δ > 0)."""
        self._motor_quantised = self.motor_encoder_step_rad > 0
        self._any_motor_quantised = bool(self._motor_quantised.any())
        self._all_motor_quantised = bool(self._motor_quantised.all())
        if self._any_motor_quantised:
            mask = self._motor_quantised
            self._mq_flat = np.flatnonzero(mask)
            self._mq_rotor_qpos = _as_slice(self.rotor_qpos[mask])
            self._mq_step = self.motor_encoder_step_rad[mask]
            adr = self._triplet_adr[:, mask]
            self._mq_adr = tuple(_as_slice(a) for a in adr)
            self._mq_all_adr = adr.reshape(-1)
        self.driver_commands: Any = None  # a CommandBuffer (rh2_sim.bus imports plant)
        """With a quantised motor encoder: the bus's :class:`~rh2_sim.bus.CommandBuffer`
        (attached by the closed loop), which says the command in effect at each step."""
        self._init_transmission(grid)
        # the readings gather through flat intp indices (the same values, ≈ 2x cheaper
        # than the (n_sim, n_joint) int32 arrays), then take the plant's shape
        flat = functools.partial(np.ascontiguousarray, dtype=np.intp)
        self._link_sensor_i = flat(self.link_sensor_adr.reshape(-1))
        self._link_dof_i = flat(self.link_dof.reshape(-1))
        self._current_i = flat(self.current_adr.reshape(-1))
        self._integrator_i = flat(self.integrator_adr.reshape(-1))
        self._tendon_i = flat(np.reshape(self.tendon, -1))
        self._kernel = self._step_kernel()
        self._timestep_s = float(model.opt.timestep)
        self._segments: tuple[Any, dict] = (None, {})
        if self._kernel is not None and self._any_motor_quantised:
            self._native_ctrl_span = slice(int(self._mq_all_adr.min()),
                                           int(self._mq_all_adr.max()) + 1)
            self._native_grid = (self._kernel.command.reshape((3, *self.shape))
                                 if self._all_motor_quantised else None)
        """The compiled per-physics-step loop (:mod:`rh2_sim.plant.native`) when the drives
        need work between physics steps and it is available; ``None``: the Python loops."""
        self.law = DriverLaw(self.gear_ratio, self.ff_accel_gain, self.ff_velocity_gain,
                             self.kp, self.ki, self.kd, self._r_over_k, self.motor_constant,
                             self.voltage_limit, self.supply_scaled, self._has_integrator)
        """The drivers' law on this plant's rows (:mod:`rh2_sim.plant.driver_law`)."""
        self._apply_constant_forces()
        self.thermal: HousingNodes | None = None
        """The winding-temperature model's housings (``None``: the model is off)."""
        if thermal.any():
            if not thermal.all():
                raise ValueError("the thermal model is on for some drives only")
            self.thermal = HousingNodes(m, self.data, motor_a, self.current_adr - 1,
                                        name(grid, "thermal"))

    # -- state -----------------------------------------------------------------------------
    def reset(self, link_position_rad: np.ndarray | float | None = None,
              qpos: np.ndarray | None = None) -> None:
        """Rest state at t = 0 with every buffer filled as if it had been so forever.

        ``qpos`` optionally sets the full configuration (free base), then
        ``link_position_rad`` (shape (n_sim, n_joint) or scalar) the links. Rotors are put at
        N θ_l (springs relaxed), velocities and currents are zero, drivers hold that position,
        and the control and sensor history buffers are filled with these values (MuJoCo
        starts them at zero otherwise).
        """
        m, d = self.model, self.data
        mujoco.mj_resetData(m, d)
        self._apply_constant_forces()
        if self.thermal is not None:
            self.thermal.reset()
        if qpos is not None:
            d.qpos[:] = qpos
        if link_position_rad is not None:
            d.qpos[self.link_qpos] = np.broadcast_to(link_position_rad, self.shape)
        theta = d.qpos[self.link_qpos]
        d.qpos[self.rotor_qpos] = self.gear_ratio * theta
        if self._load_friction:
            self._update_load_friction()
        if self.closed_loop:
            zero = np.zeros(self.shape)
            self.set_command(theta, zero, zero)
        mujoco.mj_forward(m, d)
        for a in self.motor_actuator.flat:
            n = m.actuator_history[a, 0]
            if n > 0:
                adr, num = m.actuator_ctrladr[a], m.actuator_ctrlnum[a]
                values = np.tile(d.ctrl[adr:adr + num], (n, 1))
                mujoco.mj_initCtrlHistory(m, d, int(a), None, np.ascontiguousarray(values))
        for sid in self.link_sensor_id.flat:
            n = m.sensor_history[sid, 0]
            if n > 0:
                adr, dim = m.sensor_adr[sid], m.sensor_dim[sid]
                values = np.full((n, dim), d.qpos[m.jnt_qposadr[m.sensor_objid[sid]]])
                mujoco.mj_initSensorHistory(m, d, int(sid), None,
                                            np.ascontiguousarray(values), 0.0)
        mujoco.mj_forward(m, d)

    def _apply_constant_forces(self) -> None:
        """ΔC_t on the rotors (the links' load starts at zero)."""
        self.data.qfrc_applied[:] = 0.0
        self.data.qfrc_applied[self.rotor_dof] = -self.coulomb_asymmetry_nm

    def step(self, n_steps: int = 1) -> None:
        """Advance the physics by ``n_steps`` steps (then the housings, if thermal)."""
        if self._any_motor_quantised:
            self._quantised_steps(n_steps)
        elif self._load_friction and self._kernel is not None:
            self._kernel.step(n_steps)
        elif self._load_friction:
            for _ in range(n_steps):
                self._update_load_friction()
                mujoco.mj_step(self.model, self.data)
        else:
            mujoco.mj_step(self.model, self.data, n_steps)
        if self.thermal is not None:
            self.thermal.advance(n_steps * self.model.opt.timestep)

    def _quantised_steps(self, n_steps: int, load_forces: np.ndarray | None = None) -> None:
        """``n_steps`` physics steps with the quantised motor encoder in the drivers' loop
        (with ``load_forces[k]`` in the links' generalized forces at step k, if given).

        MuJoCo's on-board controller computes e = pos − θ_m from the true rotor angle. For
        the drives whose motor encoder is quantised (Δ_m > 0) the control is written here
        before every step as the command in effect at that step (the T_ca delay of the bus,
        :class:`~rh2_sim.bus.CommandBuffer`) with ``pos = r − (q(θ_m) − θ_m)``, so that the
        controller's error, and the integrator's input, is exactly r − q(θ_m). The velocity
        and feedforward inputs are the command's (the velocity feedback uses the true motor
        velocity). The controls last sent are restored afterwards.
        """
        commands = self.driver_commands
        if commands is None:
            raise ConfigError("a quantised motor encoder needs the closed loop's command "
                              "buffer (Plant.driver_commands)")
        if self._kernel is not None:
            self._native_quantised_steps(n_steps, load_forces, commands)
            return
        m, d = self.model, self.data
        ctrl, qpos, qfrc, index = d.ctrl, d.qpos, d.qfrc_applied, self._load_index
        pos_adr, vel_adr, ff_adr = self._mq_adr
        rotor, step_rad = self._mq_rotor_qpos, self._mq_step
        cols = self._mq_flat
        cyc = commands.timing.cycle_steps
        # a drive's command in effect changes only at steps s ≡ T_ca (mod cycle)
        changes = set((commands.timing.actuator_delay_steps.reshape(-1)[cols] % cyc).tolist())
        sent = ctrl[self._mq_all_adr]
        step = int(round(d.time / m.opt.timestep))
        floor = np.floor
        if self._fused_friction:
            self._quantised_friction_steps(n_steps, load_forces, step, cyc, changes)
        else:
            r = None
            for k in range(n_steps):
                s = step + k
                if r is None or s % cyc in changes:
                    triplet = commands.in_effect(s).reshape(3, -1)
                    r = triplet[0, cols]
                    ctrl[vel_adr] = triplet[1, cols]
                    ctrl[ff_adr] = triplet[2, cols]
                theta = qpos[rotor]
                # pos − θ_m = r − q(θ_m), q(θ) = Δ ⌊θ/Δ + ½⌋ (rh2_sim.params.encoder)
                ctrl[pos_adr] = r + theta - step_rad * floor(theta / step_rad + 0.5)
                if load_forces is not None:
                    qfrc[index] = load_forces[k]
                if self._load_friction:
                    self._update_load_friction()
                mujoco.mj_step(m, d)
        ctrl[self._mq_all_adr] = sent

    def _native_quantised_steps(self, n_steps: int, load_forces: np.ndarray | None,
                                commands: Any) -> None:
        """:meth:`_quantised_steps` in compiled code (:mod:`rh2_sim.plant.native`,
        bit-identical): one call per run of steps over which no drive's command in effect
        changes (the command is taken at the run's first step, as the Python loop does)."""
        ctrl, run, span = self.data.ctrl, self._kernel, self._native_ctrl_span
        assert run is not None  # called only where the compiled loop was built
        sent = ctrl[span].copy()  # only the loop writes controls until it ends
        step = int(round(self.data.time / self._timestep_s))
        if self._segments[0] is not commands:
            self._segments = (commands, {})
        key = (step % commands.timing.cycle_steps, n_steps)
        runs = self._segments[1].get(key)
        if runs is None:
            runs = self._segments[1][key] = self._command_runs(commands, step, n_steps)
        command, grid = run.command, self._native_grid
        for k, length in runs:
            triplet = commands.in_effect(step + k)
            if grid is not None:
                grid[...] = triplet
            else:
                command[...] = triplet.reshape(3, -1)[:, self._mq_flat]
            run.step(length, None if load_forces is None else load_forces[k:k + length])
        ctrl[span] = sent

    def _command_runs(self, commands: Any, step: int, n_steps: int) -> tuple:
        """The runs (first step offset, length) of ``n_steps`` steps from ``step`` over
        which no quantised drive's command in effect changes: a drive's command changes
        only at steps s ≡ T_ca (mod cycle)."""
        cyc = commands.timing.cycle_steps
        changes = set((commands.timing.actuator_delay_steps.reshape(-1)[self._mq_flat]
                       % cyc).tolist())
        starts = [0] + [k for k in range(1, n_steps) if (step + k) % cyc in changes]
        return tuple((k, end - k) for k, end in zip(starts, starts[1:] + [n_steps],
                                                    strict=True))

    def _quantised_friction_steps(self, n_steps: int, load_forces: np.ndarray | None,
                                  step: int, cyc: int, changes: set[int]) -> None:
        """:meth:`_quantised_steps`' loop when every motor encoder is quantised and the
        friction is load-dependent: the same operations in the same order as the general
        loop and :meth:`_update_load_friction` (bit-identical), the rotor and link angles
        gathered in one indexing and no method call per step (≈ 16 → 12 µs per step on
        the legs)."""
        m, d, commands = self.model, self.data, self.driver_commands
        ctrl, qpos, qfrc, index = d.ctrl, d.qpos, d.qfrc_applied, self._load_index
        pos_adr, vel_adr, ff_adr = self._mq_adr
        cols = self._mq_flat  # every drive, in flat order (the mask is all true)
        step_rad = self._mq_step
        n = self._rotor_qpos_i.size
        gather = np.concatenate([self._rotor_qpos_i, self._link_qpos_i])
        inv, stiff = self._inv_ratio_f, self._stiffness_f
        low, high, backlash = self._play_low_f, self._play_high_f, self._backlash
        base, coef = self._base_frictionloss_f, self._motor_load_coefficient_f
        bound, rotor_dof = m.dof_frictionloss, self._rotor_dof_i
        floor, maximum, minimum, absolute = np.floor, np.maximum, np.minimum, np.abs
        mj_step = mujoco.mj_step
        r = None
        for k in range(n_steps):
            s = step + k
            if r is None or s % cyc in changes:
                triplet = commands.in_effect(s).reshape(3, -1)
                r = triplet[0, cols]
                ctrl[vel_adr] = triplet[1, cols]
                ctrl[ff_adr] = triplet[2, cols]
            angles = qpos[gather]
            theta = angles[:n]
            ctrl[pos_adr] = r + theta - step_rad * floor(theta / step_rad + 0.5)
            if load_forces is not None:
                qfrc[index] = load_forces[k]
            stretch = theta * inv - angles[n:]
            if backlash:
                stretch = stretch - minimum(maximum(stretch, low), high)
            bound[rotor_dof] = base + coef * absolute(stiff * stretch)
            mj_step(m, d)

    @property
    def plain_drives(self) -> bool:
        """True when every drive is the paper's, which ``mj_step`` alone advances: no
        winding temperature, no load-dependent friction, ideal encoders (the batched closed
        loop, :mod:`rh2_sim.simulation.batch_stepper`, steps only such plants)."""
        return not (self.thermal is not None or self._load_friction
                    or self._any_motor_quantised or self._link_quantised)

    # -- commands ---------------------------------------------------------------------------
    def set_command(
        self, position_rad: np.ndarray, velocity_rad_s: np.ndarray, acceleration_rad_s2: np.ndarray
    ) -> None:
        """Send joint-side set-points v, dv/dt, d²v/dt² to the drivers (effective after T_ca).

        The driver tracks r = N v on the motor encoder with N dv/dt, N d²v/dt² feedforward.
        """
        r, r_dot, u_ff = self.law.controls(position_rad, velocity_rad_s, acceleration_rad_s2)
        ctrl = self.data.ctrl
        pos, vel, ff = self._ctrl_index
        ctrl[pos] = r.reshape(-1)
        ctrl[vel] = r_dot.reshape(-1)
        ctrl[ff] = u_ff.reshape(-1)

    def command_writer(self, parts: np.ndarray) -> native_command.CommandWriter | None:
        """:meth:`set_command` compiled, reading the set-points from ``parts`` (3, n_sim,
        n_joint) at every ``write()`` and keeping the controls written in its ``triplets``
        (:mod:`rh2_sim.plant.native_command`; the same controls bit for bit), or None
        where unavailable (then call :meth:`set_command`)."""
        return native_command.writer(parts, self.law, self._triplet_adr, self.data.ctrl)

    def link_reader(self, link_limit_rad: float,
                    velocity_limit_rad_s: float) -> native_command.LinkReader | None:
        """:meth:`link_position` and the runaway test ``max |θ_l| <= link_limit_rad and
        max |ω_l| <= velocity_limit_rad_s`` in one compiled call
        (:class:`~rh2_sim.plant.native_command.LinkReader`), or None where unavailable."""
        return native_command.link_reader(self.data.qpos, self.data.qvel, self._link_qpos_i,
                                          self._link_dof_i, self.shape, link_limit_rad,
                                          velocity_limit_rad_s)

    def state_recorder(self, motor: np.ndarray, current: np.ndarray, spring: np.ndarray,
                       law_inputs: tuple[np.ndarray, ...],
                       ) -> native_command.StateRecorder | None:
        """The joint recording's plant readings in one compiled call per tick
        (:class:`~rh2_sim.plant.native_command.StateRecorder`: the same numbers as
        :meth:`motor_position` / N, :meth:`current_a`, :meth:`spring_torque_nm` and
        :meth:`driver_law_inputs`), or None where unavailable: with backlash or a quantised
        motor encoder (not in the kernel), no kernel, or arrays it cannot write."""
        if self._backlash or self._any_motor_quantised:
            return None
        arrays = {"rotor_qpos_i": self._rotor_qpos_i, "rotor_dof_i": self._rotor_dof_i,
                  "current_i": self._current_i,
                  "integrator_i": np.where(self._has_integrator.reshape(-1),
                                           self._integrator_i, -1),
                  "tendon_i": self._tendon_i, "gear_ratio": self.gear_ratio,
                  "scale": self.scale, "stiffness": self.stiffness}
        return native_command.state_recorder(self.data, arrays,
                                             (motor, current, spring, *law_inputs))

    def set_voltage_modulation(self, u_m: np.ndarray) -> None:
        """Open-loop drivers: terminal voltage E·u_m, u_m clipped to the modulation limit."""
        limit = self.voltage_limit
        self.data.ctrl[self.ctrl_adr] = np.clip(self.supply_scaled * u_m, -limit, limit)

    def set_load(self, tau_nm: np.ndarray) -> None:
        """Load torque τ_l on each link [N·m] (Eq. 7: it opposes the spring torque)."""
        self.data.qfrc_applied[self._load_index] = -np.broadcast_to(tau_nm,
                                                                    self.shape).reshape(-1)

    def step_with_load(self, tau_nm: np.ndarray) -> None:
        """One physics step per row of ``tau_nm`` (n_steps, n_sim, n_joint), each with its
        load torque [N·m] (:meth:`set_load` then :meth:`step`)."""
        m, d, qfrc, index = self.model, self.data, self.data.qfrc_applied, self._load_index
        if self._any_motor_quantised:
            self._quantised_steps(len(tau_nm), -np.reshape(tau_nm, (len(tau_nm), -1)))
        elif self._load_friction and self._kernel is not None:
            self._kernel.step(len(tau_nm), -np.reshape(tau_nm, (len(tau_nm), -1)))
        else:
            for force in -np.reshape(tau_nm, (len(tau_nm), -1)):
                qfrc[index] = force
                if self._load_friction:
                    self._update_load_friction()
                mujoco.mj_step(m, d)
        if self.thermal is not None:
            self.thermal.advance(len(tau_nm) * m.opt.timestep)

    # -- readings ---------------------------------------------------------------------------
    @property
    def time_s(self) -> float:
        return float(self.data.time)

    def encoder(self) -> np.ndarray:
        """Absolute-encoder reading θ_l(t − T_sc) [rad], noise-free, shape (n_sim, n_joint),
        quantised to the link encoder's counts (:mod:`rh2_sim.params.encoder`; ideal: the
        angle itself)."""
        if self._link_all_quantised:
            step = self.link_encoder_step_rad
            return step * np.floor(self._raw_encoder() / step + 0.5)
        if self._link_quantised:
            return quantise_rad(self._raw_encoder(), self.link_encoder_step_rad)
        return self._raw_encoder()

    def _raw_encoder(self) -> np.ndarray:
        """θ_l(t − T_sc) [rad], not quantised."""
        if self._encoder_source == "sensor":
            return self.data.sensordata[self._link_sensor_i].reshape(self.shape)
        if self._encoder_source == "state":
            return self.data.qpos[self._link_qpos_i].reshape(self.shape)
        reading = self.data.sensordata[self.link_sensor_adr]
        return np.where(self._encoder_from_state, self.data.qpos[self.link_qpos], reading)

    def encoder_delayed(self, extra_steps: np.ndarray) -> np.ndarray:
        """Absolute encoder read ``extra_steps`` physics steps older than T_sc [rad].

        Reads MuJoCo's sensor history (sized for the configured jitter) at the half step
        after the wanted sample, so floating-point timestamps cannot round to the wrong one
        (``mj_readSensor`` itself subtracts the sensor's configured delay).
        """
        out = np.array(self._raw_encoder(), dtype=float)
        m, d = self.model, self.data
        dt = m.opt.timestep
        result = np.zeros(1)
        for i, j in np.argwhere(extra_steps > 0):
            sid = int(self.link_sensor_id[i, j])
            age = self.sensor_delay_steps[i, j] + extra_steps[i, j]
            when = d.time - (age - 0.5) * dt + m.sensor_delay[sid]
            value = mujoco.mj_readSensor(m, d, sid, when, result, 0)
            out[i, j] = (result if value is None else value)[0]
        if self._link_quantised:
            return quantise_rad(out, self.link_encoder_step_rad)
        return out

    def command_triplets(self) -> np.ndarray:
        """The controls last written (motor side), shape (3, n_sim, n_joint)."""
        return self.data.ctrl[self._triplet_adr]

    def restore_commands(self, triplets: np.ndarray, where: np.ndarray) -> None:
        """Put back ``triplets`` (from :meth:`command_triplets`) where ``where`` is True."""
        for k in range(3):
            adr = self.ctrl_adr[where] + k
            self.data.ctrl[adr] = triplets[k][where]

    def link_position(self) -> np.ndarray:
        """θ_l [rad]."""
        return self.data.qpos[self._link_qpos_i].reshape(self.shape)

    def link_velocity(self) -> np.ndarray:
        """dθ_l/dt [rad/s]."""
        return self.data.qvel[self._link_dof_i].reshape(self.shape)

    def motor_position(self) -> np.ndarray:
        """θ_m [rad, motor side]."""
        return self.data.qpos[self._rotor_qpos_i].reshape(self.shape)

    def motor_encoder(self) -> np.ndarray:
        """What the drivers' position loop reads: q(θ_m) [rad, motor side] (θ_m where the
        motor encoder is ideal)."""
        if not self._any_motor_quantised:
            return self.motor_position()
        if self._all_motor_quantised:
            step = self.motor_encoder_step_rad
            return step * np.floor(self.motor_position() / step + 0.5)
        return quantise_rad(self.motor_position(), self.motor_encoder_step_rad)

    def motor_velocity(self) -> np.ndarray:
        """dθ_m/dt [rad/s, motor side]."""
        return self.data.qvel[self._rotor_dof_i].reshape(self.shape)

    def current_a(self) -> np.ndarray:
        """Armature current i [A] (MuJoCo's current divided by the K_t/K_b scale)."""
        return self.data.act[self._current_i].reshape(self.shape) / self.scale

    def winding_temperature_c(self) -> np.ndarray:
        """Winding temperature T_w [°C] (:mod:`rh2_sim.plant.thermal`); raises when the
        thermal model is off."""
        if self.thermal is None:
            raise ValueError("the plant has no thermal model")
        return self.thermal.winding_c()

    def driver_integrator(self) -> np.ndarray:
        """The driver's integral state ∫(r − θ_m) dt [rad·s] (0 where it has none)."""
        return self.law.integrator(self.data.act[self._integrator_i].reshape(self.shape))

    def spring_torque_nm(self) -> np.ndarray:
        """Flexible torque τ_fl = c (θ_m/N − θ_l) at the joint [N·m] (with backlash b:
        c times the part of θ_m/N − θ_l beyond ±b/2, 0 inside the play)."""
        if self._backlash:
            return self.stiffness * _beyond_play(
                self.data.ten_length[self._tendon_i].reshape(self.shape),
                self._play_low, self._play_high)
        return self.stiffness * self.data.ten_length[self._tendon_i].reshape(self.shape)

    # -- transmission: backlash and load-dependent friction (docs/plant.md) -----------------
    def _init_transmission(self, grid: np.ndarray) -> None:
        """Read the springs' dead bands (backlash) and the load-dependent friction μ.

        The per-step update works on flat ``intp`` index arrays: indexing MuJoCo's arrays
        with the (n_sim, n_joint) int32 ones costs ≈ 10 µs a time, with these ≈ 0.3 µs."""
        m = self.model
        self._play_low = m.tendon_lengthspring[self.tendon, 0]
        self._play_high = m.tendon_lengthspring[self.tendon, 1]
        self._backlash = bool(np.any(self._play_high > self._play_low))
        mu = np.vectorize(lambda el: el.load_friction_coefficient, otypes=[float])(grid)
        alpha = np.vectorize(lambda el: el.torque_transfer, otypes=[float])(grid)
        self.load_friction_coefficient = mu
        self._load_friction = bool(np.any(mu > 0))

        def flat(a: np.ndarray, dtype=float) -> np.ndarray:
            return np.ascontiguousarray(np.reshape(a, -1), dtype=dtype)

        self._rotor_qpos_i = flat(self.rotor_qpos, np.intp)
        self._link_qpos_i = flat(self.link_qpos, np.intp)
        self._rotor_dof_i = flat(self.rotor_dof, np.intp)
        self._inv_ratio_f = 1.0 / flat(self.gear_ratio)  # the tendon's coefficient on θ_m
        self._stiffness_f = flat(self.stiffness)
        self._play_low_f, self._play_high_f = flat(self._play_low), flat(self._play_high)
        self._motor_load_coefficient_f = flat(mu / (alpha * self.gear_ratio))
        self._base_frictionloss_f = m.dof_frictionloss[self._rotor_dof_i].copy()
        self._fused_friction = self._load_friction and bool(self._motor_quantised.all())
        """Every motor encoder quantised and μ > 0: :meth:`_quantised_friction_steps`."""

    def _step_kernel(self) -> StepKernel | None:
        """The compiled loop for this plant's per-step work (``None`` when it has none, or
        no loop could be built)."""
        if not (self._any_motor_quantised or self._load_friction):
            return None
        loaded = kernel()
        if loaded is None:
            return None
        lib, mj_step = loaded
        mask = self._motor_quantised
        quantised = ((self.rotor_qpos[mask], self._triplet_adr[0][mask],
                      self.motor_encoder_step_rad[mask]) if self._any_motor_quantised else None)
        friction = ((self._rotor_qpos_i, self._link_qpos_i, self._rotor_dof_i,
                     self._inv_ratio_f, self._stiffness_f, self._play_low_f, self._play_high_f,
                     self._base_frictionloss_f, self._motor_load_coefficient_f, self._backlash)
                    if self._load_friction else None)
        return StepKernel(lib, mj_step, self.model, self.data, quantised,
                          self.link_dof, friction)

    def transmitted_torque_from_state_nm(self) -> np.ndarray:
        """τ_fl [N·m] from the current ``qpos`` (not from MuJoCo's last position stage):
        the torque the next physics step's spring force is evaluated at, shape
        (n_sim, n_joint)."""
        return self._transmitted_flat().reshape(self.shape)

    def _transmitted_flat(self) -> np.ndarray:
        qpos = self.data.qpos
        stretch = qpos[self._rotor_qpos_i] * self._inv_ratio_f - qpos[self._link_qpos_i]
        if self._backlash:
            stretch = _beyond_play(stretch, self._play_low_f, self._play_high_f)
        return self._stiffness_f * stretch

    def _update_load_friction(self) -> None:
        """Rotor Coulomb bound C_t + μ |τ_fl| / (α_m N) at the state the next step starts
        from (MuJoCo builds the friction constraint from ``dof_frictionloss`` there)."""
        self.model.dof_frictionloss[self._rotor_dof_i] = (
            self._base_frictionloss_f
            + self._motor_load_coefficient_f * np.abs(self._transmitted_flat()))

    # -- the driver's voltage law ------------------------------------------------------------
    def driver_voltage_demand(self, controls: np.ndarray) -> np.ndarray:
        """The drivers' voltage law (the Siciliano loop, :mod:`rh2_sim.plant.motor_map`) at
        the current state, before the clamp: ``V' = (R/K) τ_cmd + K θ̇_m`` with
        ``τ_cmd = kp (r − θ_m) + kd (ṙ − θ̇_m) + ki ∫e + u_ff``.

        ``controls``: the triplets (r, ṙ, u_ff) in effect, shape (3, n_sim, n_joint) (from
        :class:`~rh2_sim.bus.CommandBuffer`). Returns V' [V, MuJoCo side: s × the physical
        voltage], shape (n_sim, n_joint); ``V' / voltage_limit`` is the demand relative to
        the clamp.
        """
        return self.law.voltage_demand(controls, *self.driver_law_inputs())

    def driver_law_inputs(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """What the drivers' voltage law reads from the state besides the controls: the
        motor encoder q(θ_m) [rad], θ̇_m [rad/s] and the integral state [rad·s] (0 where
        there is none), each (n_sim, n_joint): ``law.voltage_demand(controls, *inputs)``
        is :meth:`driver_voltage_demand` (element-wise, so also over stacked ticks)."""
        return self.motor_encoder(), self.motor_velocity(), self.driver_integrator()

    def driver_modulation(self, demand_v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The driver's output for the demand ``demand_v`` [V, MuJoCo side]: the voltage
        modulation u_m = V'/(s E) after the clamp |V'| ≤ ``voltage_limit`` [-], and a
        boolean array, true where it clamps."""
        return self.law.modulation(demand_v)
