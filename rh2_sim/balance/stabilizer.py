"""The stabilizer in the closed loop: before each control tick it reads what the robot
measures — the encoders as the controllers get them (``ClosedLoopStepper.encoder_rad``:
delayed by T_sc, with noise), the trunk IMU's orientation and the ankles' force/torque
(:class:`~rh2_sim.simulation.sensors.RobotSensors`, delayed by T_sc, with noise) — estimates
the CoM error and the measured ZMP (:mod:`rh2_sim.balance.estimator`, at the plan sample of
the measurement instant t − T_sc), runs the law (:mod:`rh2_sim.balance.law`) and writes joint
corrections into the :class:`CorrectedReference` the controllers read. Nothing here reads
MuJoCo's state: only the sensors and the encoders.
"""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

from rh2_sim.balance.estimator import estimate
from rh2_sim.balance.law import StabilizerLaw
from rh2_sim.balance.linearisation import PlanLinearisation
from rh2_sim.control.base import Reference
from rh2_sim.params import BusFaults
from rh2_sim.params.sensors import SensorNoise
from rh2_sim.params.stabilizer import StabilizerParams
from rh2_sim.robot.contact import STANDARD_GRAVITY_M_S2
from rh2_sim.simulation.sensors import RobotSensors, SensorFrameFaults
from rh2_sim.simulation.signals import ReferenceSignal
from rh2_sim.simulation.stepper import ClosedLoopStepper
from rh2_sim.walk.sensors import FootGeometry, foot_cop

__all__ = ["CorrectedReference", "Stabilizer", "StabilizerRecording"]


class CorrectedReference:
    """``base`` plus a joint offset that the stabilizer sets at each tick: position
    θ_d(t) + Δθ_k, velocity θ̇_d(t) + Δθ̇_k, acceleration θ̈_d(t), for every instant the
    controller asks at tick k (t − T_sc and t + T_ca). ``shape``: (n_sim, n_joint)."""

    def __init__(self, base: ReferenceSignal, shape: tuple[int, int]):
        self.base = base
        self.offset_rad = np.zeros(shape)
        self.offset_rate_rad_s = np.zeros(shape)

    def __call__(self, t_s: np.ndarray) -> Reference:
        r = self.base(t_s)
        return Reference(r.position_rad + self.offset_rad,
                         r.velocity_rad_s + self.offset_rate_rad_s, r.acceleration_rad_s2)


@dataclass(frozen=True)
class StabilizerRecording:
    """The stabilizer's per-tick estimates and corrections (n_tick first)."""

    com_error_m: np.ndarray
    """Filtered estimated CoM error (world x, y) [m], (n_tick, 2)."""
    dcm_error_m: np.ndarray
    """Estimated DCM error ξ − ξ_ref [m], (n_tick, 2)."""
    measured_zmp_m: np.ndarray
    """Measured ZMP from the ankle F/T at the planned soles [m], (n_tick, 2) (NaN: feet
    unloaded)."""
    zmp_shift_m: np.ndarray
    """Desired ZMP − planned ZMP Δp_d [m], (n_tick, 2)."""
    com_offset_m: np.ndarray
    """CoM correction Δc [m], (n_tick, 2)."""
    ankle_offset_rad: np.ndarray
    """Sole roll/pitch corrections [rad], (n_tick, 2 feet, 2)."""
    joint_offset_rad: np.ndarray
    """Joint corrections added to the reference [rad], (n_tick, n_joint)."""

    def __post_init__(self) -> None:
        for f in fields(self):
            getattr(self, f.name).setflags(write=False)


class Stabilizer:
    """The pre-control hook (:meth:`update`, ``ClosedLoopStepper(before_control=…)``) and a
    closed-loop recorder (``start``/``record``/``result``) of one walk (n_sim = 1).

    ``noise``/``rng``: the IMU and F/T noise and its generator (the sensor channel's own
    stream, :func:`rh2_sim.walk.sensors.sensor_generator`: the recorded readings are then
    exactly those the stabilizer used). ``plan_start_s``: simulation time of plan sample 0;
    ``sensor_delay_s``: T_sc. ``faults``/``fault_rng``: the bus's frame loss and jitter on
    the sensor frames and their generator (``sensor_fault_generator``: the same draws as the
    sensor recorder's, so a lost frame is lost for both and the stabilizer holds the last
    delivered reading as the recording does). Before ``plan_start_s`` (the walk's settle on
    its springs) it estimates (its filters run) and corrects nothing.
    """

    def __init__(self, params: StabilizerParams, lin: PlanLinearisation,
                 reference: CorrectedReference, noise: SensorNoise, rng: np.random.Generator,
                 *, plan_start_s: float, plan_dt_s: float, cycle_s: float,
                 sensor_delay_s: float, faults: BusFaults | None = None,
                 fault_rng: np.random.Generator | None = None):
        self.params, self.lin, self.reference = params, lin, reference
        self.noise, self.rng = noise, rng
        self.faults = BusFaults() if faults is None else faults
        self.fault_rng = np.random.default_rng(0) if fault_rng is None else fault_rng
        self.plan_start_s, self.plan_dt_s, self.t_sc = plan_start_s, plan_dt_s, sensor_delay_s
        self.omega_per_s = float(np.sqrt(STANDARD_GRAVITY_M_S2 / lin.com_height_m))
        self.law = StabilizerLaw(params, self.omega_per_s, cycle_s, n=1)

    def _sample(self, t_s: float) -> int:
        k = int(round((t_s - self.plan_start_s) / self.plan_dt_s))
        return min(max(k, 0), self.lin.n_samples - 1)

    def start(self, n_tick: int, stepper: ClosedLoopStepper) -> None:
        model, data = stepper.plant.model, stepper.plant.data
        self.sensors = RobotSensors(model, data, self.noise, self.rng,
                                    ("left_ankle", "right_ankle"))
        self.sensors.reset()
        frame_faults = SensorFrameFaults(self.faults, model.opt.timestep,
                                         self.sensors.n_frames, self.fault_rng)
        self.frame_faults = frame_faults if frame_faults.any else None
        self._held: np.ndarray | None = None
        self.feet = FootGeometry.of(model)
        self.law.reset()
        self._encoder = np.empty(0)  # set at tick 0
        self.log = {f.name: np.full((n_tick, *shape), np.nan) for f, shape in zip(
            fields(StabilizerRecording),
            ((2,), (2,), (2,), (2,), (2,), (2, 2), (self.lin.q_rad.shape[1],)), strict=True)}
        self.n = 0

    def update(self, k: int, stepper: ClosedLoopStepper) -> None:
        """Tick ``k``: estimate, run the law, write the reference's offset."""
        lin, t = self.lin, stepper.t_s
        sample = self.sensors.sample(self._read())
        fz, cop = foot_cop(sample.ankle_force_n[None], sample.ankle_torque_nm[None], self.feet)
        s = self._sample(t - self.t_sc)  # what the readings are of
        # a lost encoder frame: the last valid sample, as the controllers hold theirs
        # (before any valid one: tick 0's reading, valid or not; offline.py does the same)
        self._encoder = (np.array(stepper.encoder_rad, dtype=float) if k == 0 else
                         np.where(stepper.sample_valid, stepper.encoder_rad, self._encoder))
        com_error, zmp, loaded = estimate(lin, np.array([s]), self._encoder,
                                          sample.orientation_wxyz[None], fz, cop)
        yaw = lin.sole_yaw_rad[s]
        law = self.law
        # before the plan starts the robot settles on its springs: estimate, correct nothing
        law.step(com_error, zmp - lin.zmp_m[s], loaded, yaw[None],
                 correct=t >= self.plan_start_s - 1e-9)
        s_now = self._sample(t)
        g, h = lin.com_correction_rad_per_m[s_now], lin.ankle_correction[s_now]
        ref = self.reference
        ref.offset_rad[:] = (np.einsum("jc,nc->nj", g, law.com_offset_m)
                             + np.einsum("fjc,nfc->nj", h, law.ankle_offset_rad))
        ref.offset_rate_rad_s[:] = (np.einsum("jc,nc->nj", g, law.com_offset_rate_m_s)
                                    + np.einsum("fjc,nfc->nj", h, law.ankle_rate_rad_s))
        if self.params.foot_force_gain_m_per_n_s > 0 and t >= self.plan_start_s - 1e-9:
            law.foot_force_step(fz, lin.sole_xy_m[s][None], lin.zmp_m[s][None],
                                lin.both_feet_planned[s][None])
            # left sole raised by Δz/2, right lowered by Δz/2 (relative to the trunk)
            v = 0.5 * (lin.sole_lift_correction_rad_per_m[s_now, 0]
                       - lin.sole_lift_correction_rad_per_m[s_now, 1])
            ref.offset_rad[:] += v * law.foot_height_difference_m[:, None]
            ref.offset_rate_rad_s[:] += v * law.foot_height_difference_rate_m_s[:, None]
        self._log(k, law, zmp)

    def _read(self) -> np.ndarray:
        """This tick's readings with their noise, through the bus's frame faults: a lost
        frame holds its last delivered values (tick 0's before any delivery), as
        :func:`~rh2_sim.simulation.sensors.hold_lost_frames` does for the recording."""
        sensors = self.sensors
        if self.frame_faults is None:
            return sensors.with_noise(sensors.raw())[0]
        extra, lost = self.frame_faults.draw()
        values = sensors.with_noise(sensors.raw(extra_steps=extra))[0]
        if self._held is not None:
            values = np.where(lost[sensors.frame_of_value], self._held, values)
        self._held = values
        return values

    def _log(self, k: int, law: StabilizerLaw, zmp: np.ndarray) -> None:
        log, ref = self.log, self.reference
        log["com_error_m"][k] = law.com_error_m[0]
        log["dcm_error_m"][k] = law.dcm_error_m[0]
        log["measured_zmp_m"][k] = zmp[0]
        log["zmp_shift_m"][k] = law.zmp_shift_m[0]
        log["com_offset_m"][k] = law.com_offset_m[0]
        log["ankle_offset_rad"][k] = law.ankle_offset_rad[0]
        log["joint_offset_rad"][k] = ref.offset_rad[0]
        self.n = k + 1

    def record(self, k: int, stepper: ClosedLoopStepper) -> None:
        """Nothing: :meth:`update` logs the tick."""

    def result(self) -> StabilizerRecording:
        return StabilizerRecording(**{k: v[:self.n].copy() for k, v in self.log.items()})
