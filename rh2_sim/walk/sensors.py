"""The walk's sensor channel: what the robot's IMU and ankle force/torque sensors read at
each tick through the bus (:class:`rh2_sim.simulation.sensors.RobotSensors`), and the
centre of pressure each foot's F/T gives — measured quantities only.

Centre of pressure of a foot from its ankle F/T (Kajita et al., *Introduction to Humanoid
Robotics*, Sec. 3.2): the sensor gives the wrench (f, τ) the leg exerts on the foot about
the ankle site, in the site frame (the foot body's). With the foot static and flat (its
frame upright, when it carries load) the floor's wrench on it is f_c = −f − m_f g,
τ_c = −τ − c × m_f g (foot mass m_f, its centre of mass c in the site frame, g = (0, 0,
−9.81) m/s²: the foot's nominal parameters), and on the sole plane z = −h (h the site's
height above the sole's bottom face) the CoP is

    p_x = (−τ_c,y − h f_c,x) / f_c,z,        p_y = (τ_c,x − h f_c,y) / f_c,z.

Reported in the sole frame (the foot's ``<side>_sole`` site, x forward), NaN where the
normal force is below :data:`MIN_NORMAL_FORCE_N` (the foot off the floor).
"""

from __future__ import annotations

import operator
from dataclasses import dataclass, fields

import numpy as np

from rh2_sim.npz_header import ArraySpec
from rh2_sim.params.faults import BusFaults
from rh2_sim.params.sensors import SensorNoise
from rh2_sim.robot.contact import STANDARD_GRAVITY_M_S2
from rh2_sim.simulation.fault_rng import FAULT_STREAM
from rh2_sim.simulation.sensors import RobotSensors, SensorFrameFaults, hold_lost_frames
from rh2_sim.simulation.stepper import ClosedLoopStepper

__all__ = ["SensorRecorder", "SensorRecording", "SENSOR_ARRAYS", "MIN_NORMAL_FORCE_N",
           "SENSOR_SEED_STREAM", "sensor_generator", "sensor_fault_generator", "FootGeometry",
           "SENSOR_FRAMES"]

MIN_NORMAL_FORCE_N = 10.0
"""A foot whose measured normal force is below this [N] has no CoP (NaN): it is off the
floor, or touching it too lightly for its CoP to mean anything."""
SENSOR_SEED_STREAM = 13
"""The sensor noise's generator is ``numpy.random.default_rng([seed, 13])``: its own
stream, so the encoder noise (``default_rng(seed)``) and the physics do not change."""
SIDES = ("left", "right")
SENSOR_FRAMES = ("imu", "left_ankle", "right_ankle")
"""The sensors' bus frames (axis ``frame`` of ``sensor_frame_valid``)."""

SENSOR_ARRAYS: dict[str, ArraySpec] = {
    "imu_orientation_wxyz": ArraySpec("1", ("tick", "wxyz"),
                                      "measured trunk orientation in the world (IMU), "
                                      "delayed by T_sc, with noise"),
    "imu_gyro_rad_s": ArraySpec("rad/s", ("tick", "xyz"), "measured trunk angular velocity, "
                                                          "IMU frame"),
    "imu_accelerometer_m_s2": ArraySpec("m/s^2", ("tick", "xyz"),
                                        "measured specific force, IMU frame"),
    "ankle_force_n": ArraySpec("N", ("tick", "foot", "xyz"),
                               "measured force of the leg on the foot, ankle site frame"),
    "ankle_torque_nm": ArraySpec("N*m", ("tick", "foot", "xyz"),
                                 "measured torque of the leg on the foot about the ankle "
                                 "site, ankle site frame"),
    "foot_normal_force_n": ArraySpec("N", ("tick", "foot"),
                                     "floor normal force on the foot from its F/T"),
    "foot_cop_m": ArraySpec("m", ("tick", "foot", "xy"),
                            "centre of pressure from the foot's F/T, sole frame; NaN when "
                            "the foot carries < 10 N"),
    "sensor_frame_valid": ArraySpec("bool", ("tick", "frame"),
                                    "false where the frame was lost on the bus ([faults] "
                                    "sensor_frame_loss): its readings hold the last delivered"),
}
"""Unit, axes and meaning of every array of a walk's ``sensors.npz``."""


def sensor_generator(seed: int) -> np.random.Generator:
    """The sensor noise's generator of noise seed ``seed`` (:data:`SENSOR_SEED_STREAM`)."""
    return np.random.default_rng([seed, SENSOR_SEED_STREAM])


def sensor_fault_generator(seed: int) -> np.random.Generator:
    """The generator of the sensor frames' bus-fault draws of noise seed ``seed``
    (``default_rng([seed, 13, 0xFA17])``): its own stream, so enabling the faults changes
    neither the encoders' fault draws (:func:`rh2_sim.simulation.fault_generator`), nor any
    noise, nor the physics."""
    return np.random.default_rng([seed, SENSOR_SEED_STREAM, FAULT_STREAM])


@dataclass(frozen=True)
class FootGeometry:
    """The nominal foot parameters the CoP needs, per foot (left, right), ankle site frame."""

    mass_kg: np.ndarray
    """Foot body mass [kg], shape (2,)."""
    com_m: np.ndarray
    """Foot centre of mass [m], shape (2, 3)."""
    sole_height_m: np.ndarray
    """Height of the ankle site above the sole's bottom face h [m], shape (2,)."""
    sole_frame_m: np.ndarray
    """Sole frame origin [m], shape (2, 3)."""

    @classmethod
    def of(cls, model) -> FootGeometry:
        """From the walk's model parameters (the feet are the nominal robot's)."""
        mass, com, height, frame = [], [], [], []
        for side in SIDES:
            site = model.site(f"{side}_ankle")
            body = int(site.bodyid[0])
            geom = model.geom(f"{side}_sole")
            if np.any(site.pos != 0) or np.any(site.quat != [1, 0, 0, 0]):
                raise ValueError(f"{side}_ankle site is not the foot body's frame")
            mass.append(float(model.body_mass[body]))
            com.append(model.body_ipos[body].copy())  # body frame = site frame
            height.append(float(geom.size[2] - geom.pos[2]))
            frame.append(model.site(f"{side}_sole").pos.copy())
        return cls(np.array(mass), np.array(com), np.array(height), np.array(frame))

    def weight_n(self) -> np.ndarray:
        """Each foot's weight m_f g [N], shape (2, 3) (world z down)."""
        return self.mass_kg[:, None] * np.array([0.0, 0.0, -STANDARD_GRAVITY_M_S2])

    def weight_moment_nm(self) -> np.ndarray:
        """c × m_f g about the ankle site [N·m], shape (2, 3)."""
        return np.cross(self.com_m, self.weight_n())


def _sole_cop(fc_x, fc_y, fc_z, tc_x, tc_y, h, divide):
    """(p_x, p_y) on the sole plane z = −h, ankle site frame, from the floor's wrench on
    the foot (module docstring): floats or arrays, the same operations either way."""
    return divide(-tc_y - h * fc_x, fc_z), divide(tc_x - h * fc_y, fc_z)


def foot_cop(force_n: np.ndarray, torque_nm: np.ndarray,
             feet: FootGeometry) -> tuple[np.ndarray, np.ndarray]:
    """Normal force [N] (…, 2) and CoP [m] (…, 2, 2) in each sole frame from ankle F/T
    readings (…, 2, 3) (module docstring)."""
    fc = -force_n - feet.weight_n()
    tc = -torque_nm - feet.weight_moment_nm()
    fz = fc[..., 2]
    with np.errstate(divide="ignore", invalid="ignore"):
        x, y = _sole_cop(fc[..., 0], fc[..., 1], fz, tc[..., 0], tc[..., 1],
                         feet.sole_height_m, np.divide)
    cop = np.stack([x, y], axis=-1) - feet.sole_frame_m[:, :2]
    cop[fz < MIN_NORMAL_FORCE_N] = np.nan
    return fz, cop


class _TickCop:
    """:func:`foot_cop` of one tick's F/T values on Python floats (no per-call numpy
    overhead): the same operations in the same order, so the same numbers bit for bit."""

    def __init__(self, feet: FootGeometry):
        self.feet = [(tuple(w), tuple(m), float(h), float(o[0]), float(o[1])) for w, m, h, o
                     in zip(feet.weight_n().tolist(), feet.weight_moment_nm().tolist(),
                            feet.sole_height_m, feet.sole_frame_m, strict=True)]

    def __call__(self, ft: list[float], fz_out: np.ndarray, cop_out: np.ndarray) -> None:
        """``ft``: per foot (force x, y, z, torque x, y, z) [N, N·m], ankle site frame."""
        for i, (w, m, h, ox, oy) in enumerate(self.feet):
            fx, fy, fz, tx, ty = ft[6 * i: 6 * i + 5]
            fc_z = -fz - w[2]
            fz_out[i] = fc_z
            if fc_z < MIN_NORMAL_FORCE_N:
                cop_out[i] = np.nan
                continue
            x, y = _sole_cop(-fx - w[0], -fy - w[1], fc_z, -tx - m[0], -ty - m[1], h,
                             operator.truediv)
            cop_out[i] = (x - ox, y - oy)


@dataclass(frozen=True)
class SensorRecording:
    """Measured arrays per control tick (n_tick first); units in :data:`SENSOR_ARRAYS`."""

    imu_orientation_wxyz: np.ndarray
    imu_gyro_rad_s: np.ndarray
    imu_accelerometer_m_s2: np.ndarray
    ankle_force_n: np.ndarray
    ankle_torque_nm: np.ndarray
    foot_normal_force_n: np.ndarray
    foot_cop_m: np.ndarray
    sensor_frame_valid: np.ndarray
    """(tick, frame) bool: False where the frame (:data:`SENSOR_FRAMES`) was lost."""

    def __post_init__(self) -> None:
        for f in fields(self):
            getattr(self, f.name).setflags(write=False)

    def arrays(self) -> dict[str, np.ndarray]:
        return {f.name: getattr(self, f.name) for f in fields(self)}


class SensorRecorder:
    """The walk's one reading of :class:`RobotSensors` per tick (a closed-loop recorder):
    the delayed values gathered, the bus's frame faults drawn, and — ``live`` — at once the
    noise, the lost frames held and the feet's CoP, for a consumer in the loop
    (:meth:`read`: the balance stabilizer reads exactly what is recorded, from the same
    draws); otherwise noise and CoP are added for every tick at the end (the same numbers).
    ``noise``: the sensors' noise, ``rng``: its generator (:func:`sensor_generator`).
    ``faults``: the bus's frame loss and jitter, applied to the sensors' frames
    (:class:`SensorFrameFaults`) with draws from ``fault_rng``
    (:func:`sensor_fault_generator`); none by default."""

    def __init__(self, noise: SensorNoise, rng: np.random.Generator,
                 faults: BusFaults | None = None, fault_rng: np.random.Generator | None = None,
                 *, live: bool = False):
        self.noise, self.rng, self.live = noise, rng, live
        self.faults = BusFaults() if faults is None else faults
        self.fault_rng = np.random.default_rng(0) if fault_rng is None else fault_rng

    def start(self, n_tick: int, stepper: ClosedLoopStepper) -> None:
        model, data = stepper.plant.model, stepper.plant.data
        self.sensors = RobotSensors(model, data, self.noise, self.rng,
                                    tuple(f"{s}_ankle" for s in SIDES))
        self.sensors.reset()  # the stepper has reset the plant: history = rest values
        self.feet = FootGeometry.of(model)
        self.raw = np.empty((n_tick, self.sensors.n_values))
        self.valid = np.ones((n_tick, self.sensors.n_frames), dtype=bool)
        frame_faults = SensorFrameFaults(self.faults, model.opt.timestep,
                                         self.sensors.n_frames, self.fault_rng)
        self.frame_faults = frame_faults if frame_faults.any else None
        if self.live:
            self.values = np.empty_like(self.raw)
            self.normal_force_n = np.empty((n_tick, len(SIDES)))
            self.cop_m = np.empty((n_tick, len(SIDES), 2))
            self._cop = _TickCop(self.feet)
        self.n = 0

    def record(self, k: int, stepper: ClosedLoopStepper) -> None:
        if k < self.n:  # read already at this tick (:meth:`read`)
            return
        if self.frame_faults is None:
            self.sensors.raw(out=self.raw[k])
        else:
            extra, lost = self.frame_faults.draw()
            self.sensors.raw(out=self.raw[k], extra_steps=extra)
            self.valid[k] = ~lost
        if self.live:
            values = self.values[k]
            self.sensors.with_noise_into(self.raw[k], values)
            if self.frame_faults is not None and k > 0 and not self.valid[k].all():
                # a lost frame holds the last delivered reading, as hold_lost_frames
                held = ~self.valid[k][self.sensors.frame_of_value]
                values[held] = self.values[k - 1][held]
            self._cop(values[10:].tolist(), self.normal_force_n[k], self.cop_m[k])
        self.n = k + 1

    def read(self, k: int, stepper: ClosedLoopStepper
             ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Tick ``k``'s readings (``live`` only; views into the recording, not to be
        changed): the values (noise, held frames; :attr:`RobotSensors.n_values`,), the
        feet's normal forces [N] (2,) and CoPs [m] (2, 2) (sole frames, NaN where
        unloaded). Read once: later calls at the same tick, and :meth:`record`, keep them."""
        self.record(k, stepper)
        return self.values[k], self.normal_force_n[k], self.cop_m[k]

    def result(self) -> SensorRecording:
        """The readings with their noise (drawn here for every tick at once unless
        ``live``: the same numbers as tick by tick, :meth:`RobotSensors.with_noise`) and
        the feet's CoP."""
        n = self.n
        valid = self.valid[:n].copy()
        if self.live:
            v, fz, cop = self.values[:n], self.normal_force_n[:n].copy(), self.cop_m[:n].copy()
        else:
            v = self.sensors.with_noise(self.raw[:n])
            if not valid.all():  # a lost frame: the last delivered reading, noise and all
                v = hold_lost_frames(v, valid, self.sensors.frame_of_value)
        ft = v[:, 10:].reshape(n, 2, 6)
        force, torque = ft[..., :3].copy(), ft[..., 3:].copy()
        if not self.live:
            fz, cop = foot_cop(force, torque, self.feet)
        return SensorRecording(v[:, :4].copy(), v[:, 4:7].copy(), v[:, 7:10].copy(),
                               force, torque, fz, cop, valid)
