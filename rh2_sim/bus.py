"""CAN-bus timing of the outer loop: control clock, delays and encoder noise.

Exact semantics (all instants are physics-step boundaries; ``dt`` is the physics step):

- **Clock.** The controller ticks at t_k = k · cycle (k = 0, 1, …); ``cycle`` must be a
  whole number of physics steps.
- **Sensor → controller (T_sc).** At tick t_k the controller receives θ_l(t_k − T_sc), the
  link angle at that earlier physics-step boundary (quantised to the link encoder's counts
  if it has any: :mod:`rh2_sim.params.encoder`), plus noise. T_sc must be a whole number
  of steps. (Implemented by MuJoCo sensor history buffers; see
  :func:`rh2_sim.plant.add_joint_drive`.)
- **Noise.** Additive, white, Gaussian N(0, σ²), drawn from an explicit seeded
  :class:`numpy.random.Generator`, once per tick and joint (:class:`EncoderNoise`: one
  generator for all rows; :class:`PerRowNoise`: one generator per row, so a row's noise
  does not depend on which other rows share its model).
- **Controller → actuator (T_ca).** A command computed at t_k is used by the motor driver
  from the physics step starting at t_k + T_ca until the next command arrives (zero-order
  hold). T_ca must be a whole number of steps; commands arrive in the order sent. (MuJoCo's
  actuator history delays the controls themselves; :class:`CommandBuffer` keeps the same
  commands for the loop, which evaluates the driver's voltage law at the ticks.)
- Delays are not rounded: one that is not a whole number of physics steps is an error.
- **Faults** (:class:`rh2_sim.params.BusFaults`, off by default): per tick and joint, a
  lost sensor frame or an encoder outage makes the sample invalid (the controller holds its
  last valid input); jitter adds a uniformly drawn whole number of steps to T_sc; a lost
  command frame leaves the driver on the previous command. Fault draws use their own
  generator.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from rh2_sim.errors import ParameterError
from rh2_sim.params import BusFaults, BusParams
from rh2_sim.plant.drive import delay_steps

__all__ = ["BusTiming", "CommandBuffer", "EncoderNoise", "FaultInjector", "PerRowNoise"]


@dataclass(frozen=True)
class BusTiming:
    """Bus timing in physics steps, per drive where it may differ (shape (n_sim, n_joint))."""

    physics_step_s: float
    cycle_steps: int
    sensor_delay_steps: np.ndarray
    actuator_delay_steps: np.ndarray
    faults: tuple[BusFaults, ...]
    """One per simulation row."""

    @classmethod
    def build(cls, bus: BusParams | Sequence[BusParams], shape: tuple[int, int],
              physics_step_s: float) -> BusTiming:
        """Timing of ``bus`` (one for all drives, or one per simulation row)."""
        rows = [bus] * shape[0] if isinstance(bus, BusParams) else list(bus)
        if len(rows) != shape[0]:
            raise ParameterError("bus", f"{len(rows)} entries", f"one or {shape[0]}")
        cycles = {delay_steps("bus.cycle_s", b.cycle_s, physics_step_s) for b in rows}
        if len(cycles) != 1 or 0 in cycles:
            raise ParameterError("bus.cycle_s", sorted(cycles), "one common non-zero cycle")
        sc = np.array([[delay_steps("bus.sensor_delay_s", b.sensor_delay_s, physics_step_s)]
                       for b in rows])
        ca = np.array([[delay_steps("bus.actuator_delay_s", b.actuator_delay_s, physics_step_s)]
                       for b in rows])
        ones = np.ones(shape, dtype=int)
        for b in rows:
            delay_steps("faults.sensor_jitter_s", b.faults.sensor_jitter_s, physics_step_s)
        return cls(physics_step_s, cycles.pop(), sc * ones, ca * ones,
                   tuple(b.faults for b in rows))

    @property
    def has_faults(self) -> bool:
        return any(f.any for f in self.faults)

    @property
    def cycle_s(self) -> float:
        return self.cycle_steps * self.physics_step_s

    @property
    def sensor_delay_s(self) -> np.ndarray:
        return self.sensor_delay_steps * self.physics_step_s

    @property
    def actuator_delay_s(self) -> np.ndarray:
        return self.actuator_delay_steps * self.physics_step_s


class EncoderNoise:
    """Additive white Gaussian encoder noise, σ per drive [rad], from a seeded generator.

    The generator belongs to this object: standard normals are drawn for up to 256 ticks
    (at most ``block_values`` numbers) at a time — numpy fills arrays in order, so the values
    are exactly those of one draw per tick — and nothing else may draw from it.
    """

    def __init__(self, sigma_rad: np.ndarray | float, rng: np.random.Generator,
                 block_values: int = 65536):
        self.sigma_rad = np.asarray(sigma_rad, dtype=float)
        self.rng = rng
        self.block_values = block_values
        self._cache: np.ndarray | None = None
        self._scaled = np.empty(0)
        self._next = 0

    def __call__(self, reading_rad: np.ndarray) -> np.ndarray:
        """``reading_rad`` plus one fresh noise sample per element."""
        shape = reading_rad.shape if type(reading_rad) is np.ndarray else np.shape(reading_rad)
        cache = self._cache
        if cache is None or self._next == cache.shape[0] or cache.shape[1:] != shape:
            if cache is not None and self._next < cache.shape[0]:
                raise ValueError("EncoderNoise: the reading's shape changed mid-block")
            ticks = max(1, min(256, self.block_values // max(1, int(np.prod(shape)))))
            cache = self._cache = self.rng.standard_normal((ticks, *shape))
            # σ times the draws for the whole block at once: the same products as tick by tick
            self._scaled = self.sigma_rad * cache
            self._next = 0
        noise = self._scaled[self._next]
        self._next += 1
        return reading_rad + noise


class PerRowNoise:
    """Additive white Gaussian noise σ_i [rad] per row, from per-row seeded generators.

    :class:`EncoderNoise` draws every row from one generator, so a row's noise would depend
    on which other rows share its model. Here row i has its own generator
    ``default_rng(seed_i)``; a robustness sample's noise is then the same whatever batch it
    runs in, and whatever controller drives it (rows with equal seeds get equal noise). As
    in :class:`EncoderNoise`, each generator fills a block of ticks at once; numpy fills
    arrays in order, so the values are exactly those of one draw per tick.

    Args:
        sigma_rad: σ per drive, shape (n_sim, n_joint) or broadcastable to it.
        seeds: one non-negative integer seed per row (n_sim).
    """

    block_ticks = 256
    """Ticks drawn at once per generator."""

    def __init__(self, sigma_rad: np.ndarray | float, seeds: Sequence[int]):
        self.sigma_rad = np.asarray(sigma_rad, dtype=float)
        self.seeds = tuple(int(s) for s in seeds)
        unique = sorted(set(self.seeds))
        self._gens = [np.random.default_rng(s) for s in unique]
        self._row_of = np.array([unique.index(s) for s in self.seeds])
        self._block: np.ndarray | None = None  # (ticks, n_sim, n_joint), rows expanded
        self._next = 0

    def __call__(self, reading_rad: np.ndarray) -> np.ndarray:
        """``reading_rad`` (n_sim, n_joint) plus one fresh sample per element."""
        block = self._block
        if block is None or self._next == block.shape[0]:
            n_joint = reading_rad.shape[1]
            draws = np.stack([g.standard_normal((self.block_ticks, n_joint))
                              for g in self._gens], axis=1)
            block = self._block = self.sigma_rad * draws[:, self._row_of]
            self._next = 0
        elif block.shape[2] != reading_rad.shape[1]:
            raise ValueError("PerRowNoise: the reading's shape changed mid-block")
        noise = block[self._next]
        self._next += 1
        return reading_rad + noise


class FaultInjector:
    """Draws, tick by tick, which frames are lost and how late each sample is."""

    def __init__(self, timing: BusTiming, shape: tuple[int, int], rng: np.random.Generator):
        self.timing, self.shape, self.rng = timing, shape, rng
        for f in timing.faults:
            f.check_joints(shape[1])
        col = np.ones((1, shape[1]))
        self.sensor_loss = np.array([[f.sensor_frame_loss] for f in timing.faults]) * col
        self.command_loss = np.array([[f.command_frame_loss] for f in timing.faults]) * col
        self.jitter_steps = np.array(
            [[round(f.sensor_jitter_s / timing.physics_step_s)] for f in timing.faults]
        ) * col.astype(int)

    def sensor_valid(self, t_s: float) -> np.ndarray:
        """False where this tick's sensor frame is lost or the encoder is out."""
        valid = self.rng.random(self.shape) >= self.sensor_loss
        out = np.array([f.encoder_out_mask(t_s, self.shape[1]) for f in self.timing.faults])
        return valid & ~out

    def command_lost(self) -> np.ndarray:
        """True where this tick's command frame is lost."""
        return self.rng.random(self.shape) < self.command_loss

    def extra_sensor_steps(self) -> np.ndarray:
        """Jitter of this tick's samples, whole physics steps."""
        return self.rng.integers(0, self.jitter_steps + 1)


class CommandBuffer:
    """The commands in flight on the bus: which one each driver uses at a physics step (the
    last one sent at least T_ca before it; before the first arrival, the reset command).

    Commands are motor-side control triplets (r, ṙ, u_ff), shape (3, n_sim, n_joint), sent
    once per tick at the tick's first physics step. Any T_ca, also one per drive.
    """

    def __init__(self, timing: BusTiming, first: np.ndarray):
        """``first``: the reset command, in effect until the first command arrives."""
        self.depth = int(timing.actuator_delay_steps.max()) // timing.cycle_steps + 2
        self.buf = np.repeat(first[None], self.depth, axis=0)
        self.sent_step = np.full(self.depth, -(10**9), dtype=np.int64)
        self.timing = timing
        delays = timing.actuator_delay_steps
        # one T_ca for every drive (the usual case): one slot per step, no gather
        self._uniform_delay = int(delays.flat[0]) if np.all(delays == delays.flat[0]) else None
        self._rows, self._cols = np.indices(delays.shape)

    def push(self, step: int, command: np.ndarray) -> None:
        """Send ``command`` (3, n_sim, n_joint) at physics step ``step`` (a tick's first)."""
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
        arrived = self.sent_step[slots] == ticks * cyc
        idx = np.where(arrived, slots, -1)
        # before the first arrival: the reset command (slot content of the oldest entry)
        out = self.buf[idx, :, self._rows, self._cols]  # (n_sim, n_joint, 3)
        return np.moveaxis(out, -1, 0)
