"""The closed loop: MuJoCo physics, CAN bus and a vectorised joint controller.

Python runs only at control ticks (plus every physics step when an explicit load signal is
applied); between ticks ``mj_step(m, d, n)`` advances the physics. Bus semantics:
:mod:`rh2_sim.bus`.
"""

from __future__ import annotations

from collections.abc import Callable

import mujoco
import numpy as np

from rh2_sim.bus import BusTiming, FaultInjector
from rh2_sim.control.base import JointController, Observation
from rh2_sim.errors import ConfigError, DivergenceError
from rh2_sim.plant.plant import Plant
from rh2_sim.simulation.recording import Recording
from rh2_sim.simulation.signals import LoadSignal, ReferenceSignal

__all__ = ["run_closed_loop", "RUNAWAY_LINK_RAD", "RUNAWAY_LINK_RAD_S"]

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


class _CommandsInFlight:
    """Which command each driver is using: the last one sent at least T_ca ago."""

    def __init__(self, timing: BusTiming, first: np.ndarray):
        self.depth = int(timing.actuator_delay_steps.max()) // timing.cycle_steps + 2
        self.buf = np.repeat(first[None], self.depth, axis=0)
        self.sent_step = np.full(self.depth, -(10**9), dtype=np.int64)
        self.timing = timing
        delays = timing.actuator_delay_steps
        # one T_ca for every drive (the usual case): one slot per step, no gather
        self._uniform_delay = int(delays.flat[0]) if np.all(delays == delays.flat[0]) else None
        self._rows, self._cols = np.indices(delays.shape)

    def push(self, step: int, command: np.ndarray) -> None:
        slot = (step // self.timing.cycle_steps) % self.depth
        self.buf[slot] = command
        self.sent_step[slot] = step

    def in_effect(self, step: int) -> np.ndarray:
        """Control triplets (3, n_sim, n_joint) the drivers use at physics step ``step``."""
        cyc = self.timing.cycle_steps
        if self._uniform_delay is not None:
            tick = max((step - self._uniform_delay) // cyc, -1)
            slot = tick % self.depth if tick >= 0 else -1
            known = self.sent_step[slot] == tick * cyc
            return self.buf[slot if known else -1]
        ticks = np.maximum((step - self.timing.actuator_delay_steps) // cyc, -1)
        slots = np.where(ticks >= 0, ticks % self.depth, -1)
        idx = np.where(self.sent_step[slots] == ticks * cyc, slots, -1)
        # before the first arrival: the reset command (slot content of the oldest entry)
        out = self.buf[idx, :, self._rows, self._cols]  # (n_sim, n_joint, 3)
        return np.moveaxis(out, -1, 0)


class _Driver:
    """The drivers' voltage law, with the plant's per-drive constants gathered once."""

    def __init__(self, plant: Plant):
        self.plant = plant
        self.r_over_k = plant.resistance / plant.motor_constant
        self.limit, self.neg_limit = plant.voltage_limit, -plant.voltage_limit

    def voltage(self, ctrl: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Driver voltage modulation u_m and clamp flag from the controls in effect."""
        p = self.plant
        th, w = p.motor_position(), p.motor_velocity()
        x_i = p.driver_integrator()
        tau = p.kp * (ctrl[0] - th) + p.kd * (ctrl[1] - w) + p.ki * x_i + ctrl[2]
        v = self.r_over_k * tau + p.motor_constant * w
        clamped = np.abs(v) >= self.limit
        v = np.minimum(np.maximum(v, self.neg_limit), self.limit)  # np.clip, less overhead
        return v / p.supply_scaled, clamped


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


def run_closed_loop(
    plant: Plant,
    controller: JointController,
    reference: ReferenceSignal,
    timing: BusTiming,
    noise: Callable[[np.ndarray], np.ndarray],
    duration_s: float,
    *,
    load: LoadSignal | None = None,
    raise_on_divergence: bool = True,
    on_tick: Callable[[int, float], None] | None = None,
    initial_qpos: np.ndarray | None = None,
    fault_rng: np.random.Generator | None = None,
) -> tuple[Recording, np.ndarray]:
    """Run ``duration_s`` of closed loop from rest at θ_d(0); return the recording and a
    boolean array (n_sim, n_joint) marking runaway drives.

    With ``raise_on_divergence`` a NaN or runaway raises :class:`DivergenceError` naming
    the time, the drive and the quantity; otherwise the drive is flagged and the run goes on
    (its later samples are meaningless but stay finite where MuJoCo allows).

    ``on_tick(k, t)`` is called at every tick after the command is sent and before the
    physics advances (to record more, or to raise :class:`DivergenceError` on a fall).
    ``initial_qpos`` sets the full configuration at reset (free-floating robots); the links
    then start at θ_d(0). Bus faults configured in ``timing`` draw from ``fault_rng``
    (default: a generator seeded with 0, so runs are reproducible).
    """
    if not plant.closed_loop:
        raise ConfigError("run_closed_loop needs a plant built with closed_loop=True")
    if abs(plant.model.opt.timestep - timing.physics_step_s) > 1e-15:
        raise ConfigError("bus timing and plant use different physics steps")
    shape = plant.shape
    cyc = timing.cycle_steps
    dt = timing.physics_step_s
    n_tick = int(round(duration_s / timing.cycle_s))
    t_sc, t_ca = timing.sensor_delay_s, timing.actuator_delay_s
    zeros = np.zeros(shape)

    r0 = reference(zeros)
    plant.reset(r0.position_rad, qpos=initial_qpos)
    controller.reset(shape, timing.cycle_s)
    inflight = _CommandsInFlight(timing, plant.command_triplets())
    driver = _Driver(plant)
    faults = None
    if timing.has_faults:
        faults = FaultInjector(timing, shape,
                               np.random.default_rng(0) if fault_rng is None else fault_rng)
    valid = np.ones(shape, dtype=bool)
    delivered = np.ones(shape, dtype=bool)
    diverged = np.zeros(shape, dtype=bool)
    resets = int(plant.data.warning[_BAD_QACC].number)
    # preallocated, filled in place tick by tick; what cannot change without faults or a
    # load is filled once
    ref_rec, link_rec, enc_rec, motor_rec, setp_rec, cur_rec, um_rec, spring_rec, load_rec = (
        np.empty((n_tick, *shape)) for _ in range(9))
    sat_rec = np.empty((n_tick, *shape), dtype=bool)
    valid_rec = np.ones((n_tick, *shape), dtype=bool)
    delivered_rec = np.ones((n_tick, *shape), dtype=bool)
    time_s = np.arange(n_tick) * timing.cycle_s
    if load is None:
        load_rec[:] = zeros
    parts = np.empty((3, *shape))

    for k in range(n_tick):
        step = k * cyc
        t = step * dt
        if faults is None:
            encoder = noise(plant.encoder())
        else:
            encoder = noise(plant.encoder_delayed(faults.extra_sensor_steps()))
            valid = faults.sensor_valid(t)
        obs = Observation(t, encoder, valid, reference(t - t_sc), reference(t + t_ca))
        cmd = controller.step(obs)
        parts[0] = cmd.position_rad
        parts[1] = cmd.velocity_rad_s
        parts[2] = cmd.acceleration_rad_s2
        if not np.isfinite(parts).all():
            bad_cmd = ~np.all(np.isfinite(parts), axis=0)
            i, j = np.argwhere(bad_cmd)[0]
            if raise_on_divergence:
                raise DivergenceError(
                    f"controller {getattr(controller, 'name', '?')!r} diverged at t = {t:.4f} s: "
                    f"drive ({i}, {j}) set-point is not finite",
                    time_s=t, where=f"drive ({i}, {j})")
            diverged |= bad_cmd
            parts[:] = np.where(bad_cmd, 0.0, parts)
            parts[0] = np.where(bad_cmd, obs.ref_actuated.position_rad, parts[0])
        if faults is None:
            plant.set_command(parts[0], parts[1], parts[2])
        else:
            previous = plant.command_triplets()
            plant.set_command(parts[0], parts[1], parts[2])
            delivered = ~faults.command_lost()
            plant.restore_commands(previous, ~delivered)
            valid_rec[k] = valid
            delivered_rec[k] = delivered
        inflight.push(step, plant.command_triplets())
        link = plant.link_position()
        u_m, sat = driver.voltage(inflight.in_effect(step))
        link_rec[k] = link
        enc_rec[k] = encoder
        np.divide(plant.motor_position(), plant.gear_ratio, out=motor_rec[k])
        cur_rec[k] = plant.current_a()
        um_rec[k] = u_m
        spring_rec[k] = plant.spring_torque_nm()
        if load is not None:
            load_rec[k] = load(t)
        setp_rec[k] = parts[0]
        sat_rec[k] = sat

        for values, limit, quantity, unit in (
                (link, RUNAWAY_LINK_RAD, "link angle θ_l", "rad"),
                (plant.link_velocity(), RUNAWAY_LINK_RAD_S, "link velocity ω_l", "rad/s")):
            bad = _runaway(values, limit, quantity, unit, t, raise_on_divergence)
            if bad is not None:
                diverged |= bad
        if on_tick is not None:
            on_tick(k, t)
        if load is None:
            plant.step(cyc)
        else:
            plant.step_with_load(load((step + np.arange(cyc)) * dt))
        if plant.data.warning[_BAD_QACC].number > resets:
            resets = _check_mujoco_reset(plant, resets, t + cyc * dt, raise_on_divergence)
            diverged[:] = True
    # θ_d at the ticks, for the record: one evaluation over the whole tick grid
    ref_rec[:] = reference(np.broadcast_to(time_s[:, None, None], ref_rec.shape)).position_rad
    recording = Recording(
        time_s=time_s, reference_rad=ref_rec, link_rad=link_rec, encoder_rad=enc_rec,
        motor_rad=motor_rec, setpoint_rad=setp_rec, current_a=cur_rec,
        voltage_modulation=um_rec, saturated=sat_rec, spring_torque_nm=spring_rec,
        load_nm=load_rec, sample_valid=valid_rec, command_delivered=delivered_rec)
    return recording, diverged
