"""The robot's own sensors read through the bus: the trunk IMU (orientation, gyro,
accelerometer) and each ankle's 6-axis force/torque sensor, at the control tick.

The sensors are MuJoCo sensors of the generated model (:func:`rh2_sim.robot.robot_sensors`)
with the encoders' history delay: at a tick t they hold the value at t − T_sc, exactly
(``T_sc`` a whole number of physics steps; T_sc ≤ one step reads the value one step old,
MuJoCo computing sensors at a step's start). :meth:`RobotSensors.reset` fills the history
with the reset state's values (as :meth:`rh2_sim.plant.Plant.reset` does for the encoders),
so the first ticks read a robot that stood so forever. Additive white Gaussian noise
(:class:`rh2_sim.params.SensorNoise`) comes from this object's own generator; the
orientation's is a random rotation q ⊗ exp(δ/2), δ ~ N(0, σ² I₃). Nothing here reads
MuJoCo's state: only ``sensordata``.

Bus faults (:class:`rh2_sim.params.BusFaults`' ``sensor_frame_loss`` and
``sensor_jitter_s``, as for the encoders: :mod:`rh2_sim.bus`) hit the sensors' frames — the
IMU's one frame (orientation, gyro, accelerometer) and each ankle F/T's one frame — drawn
per tick and frame by :class:`SensorFrameFaults` from its own generator: jitter reads the
frame that many physics steps older (:meth:`RobotSensors.raw`), a lost frame holds the
previous reading (:func:`hold_lost_frames`) and is flagged.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import mujoco
import numpy as np

from rh2_sim.params.faults import BusFaults
from rh2_sim.params.sensors import SensorNoise
from rh2_sim.robot.mjcf import IMU_SITE

__all__ = ["RobotSensors", "SensorFrameFaults", "SensorSample", "hold_lost_frames",
           "quaternion_multiply"]


@dataclass(frozen=True)
class SensorSample:
    """One tick's readings (site frames: the IMU's is the trunk's, an ankle's its foot's)."""

    orientation_wxyz: np.ndarray
    """Trunk orientation in the world, unit quaternion (w, x, y, z), shape (4,)."""
    gyro_rad_s: np.ndarray
    """Trunk angular velocity [rad/s], IMU frame, shape (3,)."""
    accelerometer_m_s2: np.ndarray
    """Specific force (acceleration minus gravity) [m/s²], IMU frame, shape (3,)."""
    ankle_force_n: np.ndarray
    """Force the leg exerts on each foot [N], ankle site frame, shape (n_foot, 3)
    (MuJoCo's ``force`` sensor: the interaction between the foot and its parent)."""
    ankle_torque_nm: np.ndarray
    """Torque about each ankle site [N·m], ankle site frame, shape (n_foot, 3)."""


def _hamilton(pw, px, py, pz, qw, qx, qy, qz):
    """The Hamilton product's four components from the factors' (floats or arrays: the
    same operations in the same order either way, so the same numbers bit for bit)."""
    return (pw * qw - px * qx - py * qy - pz * qz,
            pw * qx + px * qw + py * qz - pz * qy,
            pw * qy - px * qz + py * qw + pz * qx,
            pw * qz + px * qy - py * qx + pz * qw)


def quaternion_multiply(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Hamilton product p ⊗ q of (…, 4) quaternions (w, x, y, z)."""
    return np.stack(_hamilton(*np.moveaxis(p, -1, 0), *np.moveaxis(q, -1, 0)), axis=-1)


def _small_rotation(delta: np.ndarray) -> np.ndarray:
    """Unit quaternion of the rotation vector ``delta`` (…, 3) [rad]."""
    angle = np.linalg.norm(delta, axis=-1, keepdims=True)
    half = 0.5 * angle
    axis = np.divide(delta, angle, out=np.zeros_like(delta), where=angle > 0)
    return np.concatenate([np.cos(half), np.sin(half) * axis], axis=-1)


class RobotSensors:
    """The IMU and the ankles' F/T of one walk model (:func:`rh2_sim.walk.build_leg_plant`),
    read with noise ``noise`` drawn from ``rng`` (its own: nothing else may draw from it).
    ``ankles``: the ankle sites' names (``left_ankle``, ``right_ankle``)."""

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, noise: SensorNoise,
                 rng: np.random.Generator, ankles: Sequence[str] = ("left_ankle", "right_ankle")):
        self.model, self.data, self.noise, self.rng = model, data, noise, rng
        self.ankles = tuple(ankles)
        names = [f"{IMU_SITE}_orientation", f"{IMU_SITE}_gyro", f"{IMU_SITE}_accelerometer"]
        names += [f"{a}_{kind}" for a in self.ankles for kind in ("force", "torque")]
        self.sensor_ids = np.array([model.sensor(n).id for n in names])
        adr = [np.arange(model.sensor_adr[s], model.sensor_adr[s] + model.sensor_dim[s])
               for s in self.sensor_ids]
        self._gather = np.concatenate(adr)
        """``sensordata`` indices of one tick's raw values: quaternion (4), gyro (3),
        accelerometer (3), then per ankle force (3) and torque (3)."""
        n = noise
        self._sigma = np.concatenate([[n.orientation_noise_rad] * 3, [n.gyro_noise_rad_s] * 3,
                                      [n.accelerometer_noise_m_s2] * 3,
                                      np.tile([n.force_noise_n] * 3 + [n.torque_noise_nm] * 3,
                                              len(self.ankles))])
        self._noisy = bool(self._sigma.any())
        sizes = [4 + 3 + 3] + [6] * len(self.ankles)
        self.frame_of_value = np.repeat(np.arange(len(sizes)), sizes)
        """Frame of each raw value: 0 the IMU, 1 + i ankle i's F/T."""
        self._frame_sensors = [self.sensor_ids[:3]] + [self.sensor_ids[3 + 2 * i: 5 + 2 * i]
                                                       for i in range(len(self.ankles))]
        self._sensor_delay_steps = max(1, round(
            float(model.sensor_delay[self.sensor_ids[0]]) / model.opt.timestep) + 1)
        """Age of a tick's reading in physics steps (T_sc; at least one, module docstring)."""

    @property
    def n_frames(self) -> int:
        """Bus frames per tick: the IMU's and one per ankle F/T."""
        return 1 + len(self.ankles)

    @property
    def n_values(self) -> int:
        """Raw values per tick (:meth:`raw`)."""
        return int(self._gather.size)

    def reset(self) -> None:
        """Fill the sensors' history with the values of the data's current state (call after
        the plant's reset): computed on a scratch copy, the data itself is not touched."""
        m, d = self.model, self.data
        scratch = mujoco.MjData(m)
        mujoco.mj_copyData(scratch, m, d)
        delays = m.sensor_delay[self.sensor_ids].copy()
        try:
            m.sensor_delay[self.sensor_ids] = 0.0  # the value computed now
            mujoco.mj_forward(m, scratch)
        finally:
            m.sensor_delay[self.sensor_ids] = delays
        for sid in self.sensor_ids:
            n = m.sensor_history[sid, 0]
            if n > 0:
                adr, dim = m.sensor_adr[sid], m.sensor_dim[sid]
                values = np.tile(scratch.sensordata[adr:adr + dim], (n, 1))
                mujoco.mj_initSensorHistory(m, d, int(sid), None,
                                            np.ascontiguousarray(values), 0.0)
            # what the last forward would have read from this history (read-only output)
            adr, dim = m.sensor_adr[sid], m.sensor_dim[sid]
            d.sensordata[adr:adr + dim] = scratch.sensordata[adr:adr + dim]

    def raw(self, out: np.ndarray | None = None,
            extra_steps: np.ndarray | None = None) -> np.ndarray:
        """The tick's T_sc-delayed sensor values, no noise, shape (:attr:`n_values`,)
        (into ``out`` if given). ``extra_steps`` (:attr:`n_frames`,): each frame read that
        many physics steps older still (jitter; the model's sensor history must hold them,
        :func:`rh2_sim.robot.build_spec` sizes it for the bus's ``sensor_jitter_s``)."""
        if out is None:
            out = self.data.sensordata[self._gather]
        else:
            np.take(self.data.sensordata, self._gather, out=out)
        if extra_steps is not None and np.any(extra_steps):
            self._read_older(out, extra_steps)
        return out

    def _read_older(self, out: np.ndarray, extra_steps: np.ndarray) -> None:
        """Overwrite the frames with extra delay by the history's older samples (read at
        the half step after the wanted sample, as the encoders: rh2_sim.plant.Plant)."""
        m, d = self.model, self.data
        dt = m.opt.timestep
        start = 0
        for frame, sids in enumerate(self._frame_sensors):
            extra = int(extra_steps[frame])
            for sid in sids:
                dim = int(m.sensor_dim[sid])
                if extra > 0:
                    age = self._sensor_delay_steps + extra
                    when = d.time - (age - 0.5) * dt + m.sensor_delay[sid]
                    buf = np.zeros(dim)
                    value = mujoco.mj_readSensor(m, d, int(sid), when, buf, 0)
                    out[start:start + dim] = buf if value is None else value
                start += dim

    def with_noise(self, raw: np.ndarray) -> np.ndarray:
        """``raw`` values (n_tick, :attr:`n_values`) plus noise: one row of standard normals
        per tick drawn in order (the same numbers whether ticks come one at a time or all
        together: numpy fills arrays in order)."""
        raw = np.array(raw, dtype=float, ndmin=2)
        if not self._noisy:
            return raw
        e = self.rng.standard_normal((raw.shape[0], self._sigma.size)) * self._sigma
        out = raw.copy()
        out[:, :4] = quaternion_multiply(raw[:, :4], _small_rotation(e[:, :3]))
        out[:, 4:] += e[:, 3:]
        return out

    def with_noise_into(self, raw: np.ndarray, out: np.ndarray) -> None:
        """One tick's ``raw`` values (:attr:`n_values`,) plus noise, into ``out``: the same
        draw and the same numbers, bit for bit, as :meth:`with_noise` gives that tick (the
        same operations in the same order on Python floats, with no per-call numpy
        overhead: the stabilizer's per-tick reading; ``tests/walk/test_sensors.py``)."""
        if not self._noisy:
            out[:] = raw
            return
        e = self.rng.standard_normal(self._sigma.size)
        e *= self._sigma
        np.add(raw[4:], e[3:], out=out[4:])
        d0, d1, d2 = e[:3].tolist()
        # _small_rotation: |δ| as numpy's norm sums the squares (in order), δ/|δ| if > 0
        angle = math.sqrt(d0 * d0 + d1 * d1 + d2 * d2)
        half = 0.5 * angle
        if angle > 0:
            d0, d1, d2 = d0 / angle, d1 / angle, d2 / angle
        else:
            d0 = d1 = d2 = 0.0
        sin = math.sin(half)
        w, x, y, z = raw[:4].tolist()
        out[:4] = _hamilton(w, x, y, z, math.cos(half), sin * d0, sin * d1, sin * d2)

    def sample(self, values: np.ndarray) -> SensorSample:
        """One tick's values (:attr:`n_values`,) as a :class:`SensorSample`."""
        ft = values[10:].reshape(len(self.ankles), 6)
        return SensorSample(values[:4], values[4:7], values[7:10], ft[:, :3], ft[:, 3:])

    def read(self) -> SensorSample:
        """The tick's readings: the T_sc-delayed sensor values plus noise."""
        return self.sample(self.with_noise(self.raw())[0])


class SensorFrameFaults:
    """Per tick and frame: the extra delay (whole physics steps, uniform in
    [0, ``sensor_jitter_s``]) and whether the frame is lost (probability
    ``sensor_frame_loss``), drawn in that order from ``rng`` (its own generator: the
    encoders' fault draws and every noise stay as they are)."""

    def __init__(self, faults: BusFaults, physics_step_s: float, n_frames: int,
                 rng: np.random.Generator):
        self.loss = float(faults.sensor_frame_loss)
        self.jitter_steps = int(round(faults.sensor_jitter_s / physics_step_s))
        self.n_frames, self.rng = n_frames, rng

    @property
    def any(self) -> bool:
        return bool(self.loss or self.jitter_steps)

    def draw(self) -> tuple[np.ndarray, np.ndarray]:
        """(extra steps (n_frames,) int, lost (n_frames,) bool) of one tick."""
        extra = (self.rng.integers(0, self.jitter_steps + 1, self.n_frames)
                 if self.jitter_steps else np.zeros(self.n_frames, dtype=int))
        lost = (self.rng.random(self.n_frames) < self.loss if self.loss
                else np.zeros(self.n_frames, dtype=bool))
        return extra, lost


def hold_lost_frames(values: np.ndarray, frame_valid: np.ndarray,
                     frame_of_value: np.ndarray) -> np.ndarray:
    """``values`` (n_tick, n_values) with every lost frame's values replaced by the frame's
    last delivered reading (``frame_valid`` (n_tick, n_frames); ``frame_of_value`` maps a
    value to its frame). Before a frame's first delivery the robot's reading of tick 0 (the
    standing robot's, whose history is its rest state) is held."""
    valid = np.asarray(frame_valid, dtype=bool)
    n_tick = valid.shape[0]
    ticks = np.where(valid, np.arange(n_tick)[:, None], 0)
    last = np.maximum.accumulate(ticks, axis=0)  # (n_tick, n_frames): last delivered tick
    return values[last[:, frame_of_value], np.arange(values.shape[1])]
