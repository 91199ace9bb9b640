"""The stabilizer in the closed loop: before each control tick it reads what the robot
measures — the encoders as the controllers get them (``ClosedLoopStepper.encoder_rad``:
delayed by T_sc, with noise), the trunk IMU's orientation and the ankles' force/torque
(the walk's sensor channel, :class:`~rh2_sim.walk.sensors.SensorRecorder` ``live``: delayed
by T_sc, with noise, read once per tick and recorded as read) — estimates the CoM error and
the measured ZMP (:mod:`rh2_sim.balance.estimator`, at the plan sample of the measurement
instant t − T_sc), runs the law (:mod:`rh2_sim.balance.law`) and writes joint corrections
into the :class:`CorrectedReference` the controllers read. Nothing here reads MuJoCo's
state: only the sensors and the encoders.
"""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

from rh2_sim.balance import native_update
from rh2_sim.balance.estimator import estimate_tick
from rh2_sim.balance.heading import HeadingFeedback, heading_of_wxyz_rad
from rh2_sim.balance.law import StabilizerLaw
from rh2_sim.balance.linearisation import PlanLinearisation
from rh2_sim.balance.posture import SoleTiltCompensation
from rh2_sim.balance.step_adjustment import StepAdjustment
from rh2_sim.control.base import Reference
from rh2_sim.params.stabilizer import StabilizerParams
from rh2_sim.robot.contact import STANDARD_GRAVITY_M_S2
from rh2_sim.simulation.signals import ReferenceSignal
from rh2_sim.simulation.stepper import ClosedLoopStepper
from rh2_sim.walk.sensors import SensorRecorder

__all__ = ["CorrectedReference", "Stabilizer", "StabilizerRecording"]


class CorrectedReference:
    """``base`` plus a joint offset that the stabilizer sets at each tick: position
    θ_d(t) + Δθ_k, velocity θ̇_d(t) + Δθ̇_k, acceleration θ̈_d(t), for every instant the
    controller asks at tick k (t − T_sc and t + T_ca). ``shape``: (n_sim, n_joint)."""

    def __init__(self, base: ReferenceSignal, shape: tuple[int, int]):
        self.base = base
        self.offset_rad = np.zeros(shape)
        self.offset_rate_rad_s = np.zeros(shape)

    @property
    def scalar_instant(self) -> bool:
        """``base``'s: whether a float ``t_s`` is one instant for every joint, the same
        numbers as the (n_sim, n_joint) array of it (``PlanReference.scalar_instant``; the
        offset is per joint, the same at every instant of the tick), so the closed loop
        asks the walk's reference at float instants as it asks the plan's."""
        return bool(getattr(self.base, "scalar_instant", False))

    def __call__(self, t_s: np.ndarray | float) -> Reference:
        r = self.base(t_s)  # type: ignore[arg-type]  # a float only when scalar_instant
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
    sole_tilt_offset_rad: np.ndarray
    """The sole tilt compensation's sole roll/pitch corrections (balance/posture.py) [rad],
    (n_tick, 2 feet, 2); zero when it is off. Its joint corrections are in
    ``joint_offset_rad``."""

    def __post_init__(self) -> None:
        for f in fields(self):
            getattr(self, f.name).setflags(write=False)


class Stabilizer:
    """The pre-control hook (:meth:`update`, ``ClosedLoopStepper(before_control=…)``) and a
    closed-loop recorder (``start``/``record``/``result``) of one walk (n_sim = 1).

    ``sensors``: the walk's sensor channel (``live``; a recorder of the same closed loop,
    listed before the stabilizer): the IMU and F/T readings with their noise, the bus's
    frame faults and lost frames held are its, read once per tick — the recorded readings
    are exactly those the stabilizer used. ``plan_start_s``: simulation time of plan sample
    0; ``sensor_delay_s``: T_sc. Before ``plan_start_s`` (the walk's settle on its springs)
    it estimates (its filters run) and corrects nothing.
    """

    def __init__(self, params: StabilizerParams, lin: PlanLinearisation,
                 reference: CorrectedReference, sensors: SensorRecorder,
                 *, plan_start_s: float, plan_dt_s: float, cycle_s: float,
                 sensor_delay_s: float, heading: HeadingFeedback | None = None,
                 step_adjustment: StepAdjustment | None = None,
                 posture: SoleTiltCompensation | None = None):
        if not sensors.live:
            raise ValueError("the stabilizer reads a live SensorRecorder (live=True)")
        self.params, self.lin, self.reference = params, lin, reference
        self.sensors = sensors
        self.plan_start_s, self.plan_dt_s, self.t_sc = plan_start_s, plan_dt_s, sensor_delay_s
        self.omega_per_s = float(np.sqrt(STANDARD_GRAVITY_M_S2 / lin.com_height_m))
        self.law = StabilizerLaw(params, self.omega_per_s, cycle_s, n=1)
        self.heading = heading  # a turning walk's heading feedback (balance/heading.py)
        self.step_adjustment = step_adjustment  # balance/step_adjustment.py, or None
        self.posture = posture  # the sole tilt compensation (balance/posture.py)
        # per plan sample: the joints' motion [rad/m] for Δz (left sole raised by Δz/2,
        # right lowered by Δz/2)
        self._lift_rad_per_m = 0.5 * (lin.sole_lift_correction_rad_per_m[:, 0]
                                      - lin.sole_lift_correction_rad_per_m[:, 1])

    def _sample(self, t_s: float) -> int:
        k = int(round((t_s - self.plan_start_s) / self.plan_dt_s))
        return min(max(k, 0), self.lin.n_samples - 1)

    def start(self, n_tick: int, stepper: ClosedLoopStepper) -> None:
        self.law.reset()
        if self.heading is not None:
            self.heading.reset()
        if self.step_adjustment is not None:
            self.step_adjustment.reset()
        if self.posture is not None:
            self.posture.reset()
        self._encoder = np.empty(0)  # set at tick 0
        self.log = {f.name: np.full((n_tick, *shape), np.nan) for f, shape in zip(
            fields(StabilizerRecording),
            ((2,), (2,), (2,), (2,), (2,), (2, 2), (self.lin.q_rad.shape[1],), (2, 2)),
            strict=True)}
        self.n = 0
        # the compiled update (balance/native_update.py; None: this Python one)
        self._native = native_update.bind(self, n_tick, stepper)

    def update(self, k: int, stepper: ClosedLoopStepper) -> None:
        """Tick ``k``: estimate, run the law, write the reference's offset."""
        if self._native is not None:  # the same numbers, compiled
            self._native.update(k, stepper)
            self.n = k + 1
            return
        lin, t = self.lin, stepper.t_s
        values, fz, cop = self.sensors.read(k, stepper)
        s = self._sample(t - self.t_sc)  # what the readings are of
        # a lost encoder frame: the last valid sample, as the controllers hold theirs
        # (before any valid one: tick 0's reading, valid or not; offline.py does the same)
        self._encoder = (np.array(stepper.encoder_rad, dtype=float) if k == 0 else
                         np.where(stepper.sample_valid, stepper.encoder_rad, self._encoder))
        com_error, zmp, loaded = estimate_tick(lin, s, self._encoder[0], values[:4], fz, cop)
        if self.step_adjustment is not None:  # in the plan as the adjustments shifted it
            shift = self.step_adjustment.estimate_shift_m(s, loaded)
            com_error, zmp = com_error + shift, zmp + shift
            jump = self.step_adjustment.take_frame_step_m(s)
            if jump is not None:  # the filters' state moves with the frame
                self.law.com_error_m[:] += jump
                self.law.zmp_error_m[:] += jump
        yaw = lin.sole_yaw_rad[s]
        law = self.law
        # before the plan starts the robot settles on its springs: estimate, correct nothing
        law.step(com_error, zmp - lin.zmp_m[s], loaded, yaw[None],
                 correct=t >= self.plan_start_s - 1e-9)
        s_now = self._sample(t)
        g, h = lin.com_correction_rad_per_m[s_now], lin.ankle_correction[s_now]
        ref = self.reference
        # offset and rate as two rows of one product (each row's sums as alone)
        both = (np.einsum("jc,nc->nj", g, np.concatenate([law.com_offset_m,
                                                          law.com_offset_rate_m_s]))
                + np.einsum("fjc,nfc->nj", h, np.concatenate([law.ankle_offset_rad,
                                                              law.ankle_rate_rad_s])))
        ref.offset_rad[:], ref.offset_rate_rad_s[:] = both[:1], both[1:]
        if self.posture is not None:  # the stance sole's measured tilt, at its ankle
            self.posture.step(s, self._encoder[0], values[:4], fz,
                              correct=t >= self.plan_start_s - 1e-9)
            offset, rate = self.posture.joint_offsets(h)
            ref.offset_rad[:] += offset
            ref.offset_rate_rad_s[:] += rate
        if self.params.foot_force_gain_m_per_n_s > 0 and t >= self.plan_start_s - 1e-9:
            law.foot_force_step(fz[None], lin.sole_xy_m[s][None], lin.zmp_m[s][None],
                                lin.both_feet_planned[s][None])
            # left sole raised by Δz/2, right lowered by Δz/2 (relative to the trunk)
            v = self._lift_rad_per_m[s_now]
            ref.offset_rad[:] += v * law.foot_height_difference_m[:, None]
            ref.offset_rate_rad_s[:] += v * law.foot_height_difference_rate_m_s[:, None]
        if self.step_adjustment is not None and t >= self.plan_start_s - 1e-9:
            self._step_adjustment(s, s_now, t, law.dcm_error_m[0], fz)
        if self.heading is not None:  # the swing feet's yaw from the IMU's heading
            self._heading(s, s_now, t, values[:4], fz)
        self._log(k, law, zmp)

    def _heading(self, s: int, s_now: int, t: float, orientation_wxyz: np.ndarray,
                 foot_force_n: np.ndarray) -> None:
        """Add the heading feedback's sole corrections (balance/heading.py) to the offset."""
        heading = self.heading
        assert heading is not None
        # the joints' error against the reference they got (this tick's law offset and the
        # heading corrections so far)
        held = heading.joint_offset_rad(s_now)
        error = (self._encoder.reshape(-1)
                 - (self.lin.q_rad[s] + self.reference.offset_rad[0] + held))
        heading.step(s, heading_of_wxyz_rad(orientation_wxyz), t - self.plan_start_s, error,
                     foot_force_n, correct=t >= self.plan_start_s - 1e-9)
        offset, rate = heading.joint_offsets(s_now)
        self.reference.offset_rad[:] += offset
        self.reference.offset_rate_rad_s[:] += rate

    def _step_adjustment(self, s: int, s_now: int, t: float, dcm_error_m: np.ndarray,
                         foot_force_n: np.ndarray) -> None:
        """Add the step adjustment's sole corrections (balance/step_adjustment.py)."""
        adjust = self.step_adjustment
        assert adjust is not None
        adjust.step(s, dcm_error_m, t - self.plan_start_s, foot_force_n)
        offset, rate = adjust.joint_offsets(s_now)
        self.reference.offset_rad[:] += offset
        self.reference.offset_rate_rad_s[:] += rate

    def _log(self, k: int, law: StabilizerLaw, zmp: np.ndarray) -> None:
        log, ref = self.log, self.reference
        log["com_error_m"][k] = law.com_error_m[0]
        log["dcm_error_m"][k] = law.dcm_error_m[0]
        log["measured_zmp_m"][k] = zmp[0]
        log["zmp_shift_m"][k] = law.zmp_shift_m[0]
        log["com_offset_m"][k] = law.com_offset_m[0]
        log["ankle_offset_rad"][k] = law.ankle_offset_rad[0]
        log["joint_offset_rad"][k] = ref.offset_rad[0]
        log["sole_tilt_offset_rad"][k] = 0.0 if self.posture is None else self.posture.offset_rad
        self.n = k + 1

    def record(self, k: int, stepper: ClosedLoopStepper) -> None:
        """Nothing: :meth:`update` logs the tick."""

    def result(self) -> StabilizerRecording:
        if self._native is not None:
            self._native.sync()
        return StabilizerRecording(**{k: v[:self.n].copy() for k, v in self.log.items()})
