"""One closed-loop walk: plan → leg plant → bus → controllers → recording."""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import numpy as np

from rh2_sim.bus import BusTiming, EncoderNoise
from rh2_sim.errors import ParameterError
from rh2_sim.params import BusParams
from rh2_sim.planning import GaitPlan, plan_gait
from rh2_sim.robot.registry import robot_entry
from rh2_sim.simulation import fault_generator, run_closed_loop
from rh2_sim.simulation.pushes import PushSchedule
from rh2_sim.simulation.recorders import Recorder, WindingTemperatureRecorder
from rh2_sim.simulation.recording import Recording
from rh2_sim.walk.bodies import BodyRecorder, BodyRecording
from rh2_sim.walk.config import WalkConfig
from rh2_sim.walk.gains import LegGains, load_leg_gains
from rh2_sim.walk.legs import DEFAULT_SINK_M, LegPlant, build_leg_plant
from rh2_sim.walk.phases import phase_windows_s
from rh2_sim.walk.reference import PlanReference
from rh2_sim.walk.sensors import (
    SensorRecorder,
    SensorRecording,
    sensor_fault_generator,
    sensor_generator,
)

if TYPE_CHECKING:
    from rh2_sim.balance.stabilizer import StabilizerRecording

__all__ = ["WalkResult", "WalkSetup", "run_walk", "walk_recording_bytes", "walk_setup"]


@dataclass(frozen=True)
class WalkResult:
    """Everything a walk produced."""

    config: WalkConfig
    plan: GaitPlan
    gains: LegGains
    legs: LegPlant
    joints: Recording
    """Joint recording, (n_tick, 1, 12)."""
    bodies: BodyRecording
    sensors: SensorRecording
    """What the robot's IMU and ankle F/T read at each tick (through the bus)."""
    plan_index: np.ndarray
    """Plan sample of each tick (clipped to the plan), shape (n_tick,)."""
    wall_time_s: float
    """Wall time of the closed-loop simulation alone [s]."""
    diverged: bool
    winding_temperature_c: np.ndarray | None = None
    """Winding temperature per tick and joint [°C], (n_tick, 12); ``None``: the thermal
    model was off (:mod:`rh2_sim.walk.thermal`)."""
    stabilizer: StabilizerRecording | None = None
    """The balance stabilizer's estimates and corrections, ``None`` when it was off (the
    joint recording's reference is then the plan's; with it on, the corrected reference
    the controllers received)."""

    @property
    def time_s(self) -> np.ndarray:
        return self.joints.time_s

    @property
    def phase_windows_s(self) -> dict[str, tuple[float, float]]:
        """Simulation-time windows [s] of the plan's phases after the settle
        (:func:`rh2_sim.walk.phases.phase_windows_s`)."""
        return phase_windows_s(self.plan.gait, self.config.settle_s)

    @property
    def sim_time_s(self) -> float:
        return float(self.joints.time_s.size * self.config.scenario.timing.control_dt_s)

    @property
    def realtime_factor(self) -> float:
        return self.sim_time_s / self.wall_time_s


def walk_recording_bytes(config: WalkConfig, n_runs: int = 1) -> float:
    """A lower bound of the memory ``n_runs`` walks of ``config`` (one shared plan) fill
    [bytes]: the plan (a configuration, its rates and the joint references per control
    sample), per run the joint, sensor and body recordings (at least one body per
    joint, plus the trunk), all float64. Checked before planning, so an absurd duration is
    refused at once."""
    n_joint = len(robot_entry(config.robot).joint_names)
    dt = config.scenario.timing.control_dt_s
    n_plan = config.scenario.plan_duration_s / dt + 1
    n_tick = config.duration_s / dt
    plan_floats = (n_joint + 7) + 2 * (n_joint + 6) + 3 * n_joint  # q, v, a; q, qd, qdd
    body_floats = 7 * (n_joint + 1) + 6 + 3 + 1 + 2 + 1  # pose per body, soles, CoM, ...
    body_floats += (4 + 3 + 3 + 12) + 2 + 4  # sensors: readings, feet's Fz and CoP
    if config.stabilizer_enabled:  # its linearisation per plan sample, its log per tick
        plan_floats += n_joint * (1 + 2 * 3 + 2 + 2 * 2) + 2 * 3 * 2 + 2 * 2 + 2 + 2
        body_floats += 5 * 2 + 4 + n_joint
    return 8 * n_plan * plan_floats + n_runs * (8 * n_tick * body_floats
                                                + Recording.bytes_for(n_tick, n_joint))


@dataclass(frozen=True)
class WalkSetup:
    """What one walk of ``config`` simulates, built before its closed loop
    (:func:`walk_setup`): shared by the single walk and the batched walks
    (:mod:`rh2_sim.walk.batch`)."""

    bus: BusParams
    """The scenario's bus with its faults."""
    legs: LegPlant
    reference: PlanReference
    gains: LegGains
    timing: BusTiming
    noise: EncoderNoise
    initial_qpos: np.ndarray
    duration_s: float
    """Simulated time [s] (:meth:`WalkConfig.duration_for_s` of the plan)."""
    pushes: PushSchedule | None


def walk_setup(config: WalkConfig, plan: GaitPlan,
               drive_scales: Mapping[str, Mapping[str, float]] | None = None) -> WalkSetup:
    """Build the plant, reference, gains, bus timing, encoder noise, initial pose, duration
    and pushes of one walk of ``config`` on ``plan``; ``drive_scales``: per-joint factors
    of drive parameters (:func:`rh2_sim.walk.legs.build_leg_plant`)."""
    sc = config.scenario
    bus = replace(sc.bus, faults=sc.faults.bus_faults(robot_entry(config.robot).joint_names,
                                                      config.settle_s))
    assert config.gains_path is not None  # WalkConfig.__post_init__ resolves it
    legs = build_leg_plant(bus, config.physics_step_s, config.robot, sc.plant,
                           thermal=config.thermal, drive_scales=drive_scales)
    cols = [plan.joint_names.index(n) for n in legs.joint_names]
    reference = PlanReference(plan.time_s, plan.q_rad[:, cols], plan.qd_rad_per_s[:, cols],
                              plan.qdd_rad_per_s2[:, cols], time_offset_s=config.settle_s)
    gains = load_leg_gains(config.controller, config.gains_path)
    timing = BusTiming.build(bus, legs.plant.shape, config.physics_step_s)
    noise = EncoderNoise(bus.encoder_noise_rad, np.random.default_rng(config.seed))
    qpos = legs.qpos_from_plan(plan.configuration[0], plan.q_rad[0, cols], DEFAULT_SINK_M)
    duration_s = config.duration_for_s(plan.gait.duration_s)  # the plan's, whatever its gait
    pushes = (PushSchedule(sc.disturbances, legs.model, config.physics_step_s)
              if sc.disturbances else None)
    return WalkSetup(bus, legs, reference, gains, timing, noise, qpos, duration_s, pushes)


def run_walk(config: WalkConfig, plan: GaitPlan | None = None, *,
             on_tick: Callable[[int, float], None] | None = None,
             recorders: Sequence[Recorder] = (),
             stop_s: float | None = None,
             drive_scales: Mapping[str, Mapping[str, float]] | None = None) -> WalkResult:
    """Simulate ``config``; ``plan`` (the scenario's) is computed when not given.
    ``on_tick(k, t)`` is called at every control tick (progress); ``recorders`` record
    more channels (read their ``result()`` afterwards). ``stop_s`` [s] ends the
    simulation that early (simulation time, > 0): the result then covers only the first
    part of the walk (tests, benchmarks, studies of an early window); the whole walk when
    ``None``. ``drive_scales``: per-joint factors of drive parameters (default: none; the
    walk study's draws, :func:`rh2_sim.walk.legs.build_leg_plant`)."""
    if stop_s is not None and not (0.0 < stop_s < float("inf")):
        raise ParameterError("stop_s", stop_s, "a finite time > 0 s, or None")
    sc = config.scenario
    plan = plan_gait(sc) if plan is None else plan
    setup = walk_setup(config, plan, drive_scales)
    bus, legs, reference, timing, noise = (setup.bus, setup.legs, setup.reference,
                                           setup.timing, setup.noise)
    qpos, duration_s, pushes, gains = (setup.initial_qpos, setup.duration_s, setup.pushes,
                                       setup.gains)
    if stop_s is not None:
        duration_s = min(duration_s, stop_s)
    controller = gains.build(legs.joint_names)
    bodies = BodyRecorder()
    # the bus's frame loss and jitter hit the sensors' frames too, drawn from their own
    # generator (the encoders' draws and every noise unchanged)
    faulty = bool(bus.faults.sensor_frame_loss or bus.faults.sensor_jitter_s)
    sensors = SensorRecorder(sc.sensors, sensor_generator(config.seed),
                             bus.faults if faulty else None,
                             sensor_fault_generator(config.seed) if faulty else None,
                             live=config.stabilizer_enabled)  # the stabilizer reads it
    windings = (WindingTemperatureRecorder(),) if config.thermal is not None else ()
    stabilizer = (_stabilizer(config, plan, legs, reference, legs.plant.shape, sensors)
                  if config.stabilizer_enabled else None)
    start = time.perf_counter()
    joints, diverged = run_closed_loop(
        legs.plant, controller, reference if stabilizer is None else stabilizer.reference,
        timing, noise, duration_s,
        recorders=(bodies, sensors, *windings, *recorders,
                   *([stabilizer] if stabilizer else [])),
        on_tick=on_tick, initial_qpos=qpos, raise_on_divergence=False,
        fault_rng=fault_generator(config.seed), pushes=pushes,
        before_control=None if stabilizer is None else stabilizer.update)
    wall = time.perf_counter() - start
    index = np.clip(np.arange(joints.time_s.size) - config.settle_ticks, 0, plan.n_samples - 1)
    record = None
    if stabilizer is not None:  # errors against the reference the controllers received
        record = stabilizer.result()
        grid = np.broadcast_to(joints.time_s[:, None, None], joints.reference_rad.shape)
        joints = replace(joints, reference_rad=reference(grid).position_rad
                         + record.joint_offset_rad[:, None, :])
    return WalkResult(config, plan, gains, legs, joints, bodies.result(), sensors.result(),
                      index, wall, bool(diverged.any()),
                      winding_temperature_c=windings[0].result()[:, 0, :] if windings else None,
                      stabilizer=record)


def _stabilizer(config: WalkConfig, plan: GaitPlan, legs: LegPlant, reference: PlanReference,
                shape: tuple[int, int], sensors: SensorRecorder):
    """The walk's balance stabilizer (:mod:`rh2_sim.balance`): the plan linearised for the
    plant's joints, reading the walk's sensor channel ``sensors`` (live)."""
    from rh2_sim.balance.heading import (
        HeadingFeedback,
        heading_feedback_runs,
        linearise_heading,
    )
    from rh2_sim.balance.linearisation import linearise_plan
    from rh2_sim.balance.stabilizer import CorrectedReference, Stabilizer
    from rh2_sim.balance.step_adjustment import StepAdjustment

    sc = config.scenario
    soles = (sc.robot.left_sole_frame, sc.robot.right_sole_frame)
    lin = linearise_plan(plan, config.robot, soles, legs.joint_names)
    heading = (HeadingFeedback(linearise_heading(plan, config.robot, soles, legs.joint_names),
                               sc.bus.cycle_s, sc.stabilizer)
               if heading_feedback_runs(sc.stabilizer, plan.gait) else None)
    adjust = (StepAdjustment(heading.lin, sc.stabilizer)
              if heading is not None and (sc.stabilizer.step_adjustment_gain > 0
                                          or sc.stabilizer.step_adjustment_lateral_gain > 0)
              else None)
    return Stabilizer(sc.stabilizer, lin, CorrectedReference(reference, shape), sensors,
                      plan_start_s=config.settle_s,
                      plan_dt_s=float(plan.time_s[1] - plan.time_s[0]),
                      cycle_s=sc.bus.cycle_s, sensor_delay_s=sc.bus.sensor_delay_s,
                      heading=heading, step_adjustment=adjust,
                      posture=_sole_tilt(config, plan, legs))


def _sole_tilt(config: WalkConfig, plan: GaitPlan, legs: LegPlant):
    """The stabilizer's sole tilt compensation (:mod:`rh2_sim.balance.posture`), ``None``
    when ``[stabilizer] sole_roll_gain``, ``sole_pitch_gain`` and their feedforward gains
    are 0 (off: nothing runs)."""
    from rh2_sim.balance.posture import SoleTiltCompensation, linearise_sole_tilt

    sc = config.scenario
    p = sc.stabilizer
    feedforward = (p.sole_roll_feedforward_gain, p.sole_pitch_feedforward_gain)
    if not (p.sole_roll_gain > 0 or p.sole_pitch_gain > 0 or max(feedforward) > 0):
        return None
    lin = linearise_sole_tilt(plan, config.robot, (sc.robot.left_sole_frame,
                                                   sc.robot.right_sole_frame), legs.joint_names,
                              (sc.robot.sole_length_m, sc.robot.sole_width_m))
    return SoleTiltCompensation(lin, (p.sole_roll_gain, p.sole_pitch_gain), p.sole_tilt_time_s,
                                p.max_sole_tilt_offset_rad, sc.bus.cycle_s, feedforward)
