"""One closed-loop walk: plan → leg plant → bus → controllers → recording."""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, replace

import numpy as np

from rh2_sim.bus import BusTiming, EncoderNoise
from rh2_sim.params import BusParams
from rh2_sim.planning import GaitPlan, plan_gait
from rh2_sim.robot.registry import robot_entry
from rh2_sim.simulation import fault_generator, run_closed_loop
from rh2_sim.simulation.pushes import PushSchedule
from rh2_sim.simulation.recorders import Recorder
from rh2_sim.simulation.recording import Recording
from rh2_sim.walk.bodies import BodyRecorder, BodyRecording
from rh2_sim.walk.config import WalkConfig
from rh2_sim.walk.gains import LegGains, load_leg_gains
from rh2_sim.walk.legs import DEFAULT_SINK_M, LegPlant, build_leg_plant
from rh2_sim.walk.phases import phase_windows_s
from rh2_sim.walk.reference import PlanReference
from rh2_sim.walk.sensors import SensorRecorder, SensorRecording, sensor_generator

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
                           drive_scales=drive_scales)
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
             max_duration_s: float | None = None,
             drive_scales: Mapping[str, Mapping[str, float]] | None = None) -> WalkResult:
    """Simulate ``config``; ``plan`` (the scenario's) is computed when not given.
    ``on_tick(k, t)`` is called at every control tick (progress); ``recorders`` record
    more channels (read their ``result()`` afterwards). ``max_duration_s``: simulate at
    most this long [s] (the walk's first ticks: tests, benchmarks; default: all of it).
    ``drive_scales``: per-joint factors of drive parameters (default: none; the walk
    study's draws, :func:`rh2_sim.walk.legs.build_leg_plant`)."""
    plan = plan_gait(config.scenario) if plan is None else plan
    setup = walk_setup(config, plan, drive_scales)
    legs, reference, timing, noise = setup.legs, setup.reference, setup.timing, setup.noise
    qpos, duration_s, pushes = setup.initial_qpos, setup.duration_s, setup.pushes
    if max_duration_s is not None:
        duration_s = min(duration_s, max_duration_s)
    gains = setup.gains
    controller = gains.build(legs.joint_names)
    bodies = BodyRecorder()
    sensors = SensorRecorder(config.scenario.sensors, sensor_generator(config.seed))
    start = time.perf_counter()
    joints, diverged = run_closed_loop(legs.plant, controller, reference, timing, noise,
                                       duration_s, recorders=(bodies, sensors, *recorders),
                                       on_tick=on_tick, initial_qpos=qpos,
                                       raise_on_divergence=False,
                                       fault_rng=fault_generator(config.seed),
                                       pushes=pushes)
    wall = time.perf_counter() - start
    index = np.clip(np.arange(joints.time_s.size) - config.settle_ticks, 0, plan.n_samples - 1)
    return WalkResult(config, plan, gains, legs, joints, bodies.result(), sensors.result(),
                      index, wall, bool(diverged.any()))
