"""Many walks of one plan simulated together (:class:`~rh2_sim.simulation.batch_stepper.
BatchStepper`): one plant per walk (each walk's ``[plant]`` errors and ``[bus]``), one
controller vectorised over the walks' rows, the physics on native threads.

Walk i of a batch records exactly what :func:`rh2_sim.walk.run_walk` records for its
config alone (bit for bit) up to the tick where it falls: with ``stop_on_fall`` a walk
whose trunk tilts beyond the fall criterion or that touches the floor with another body
than a sole (:class:`~rh2_sim.walk.falls.FallCriteria`) is stopped after that tick; its
recordings end there (and cost nothing afterwards).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np

from rh2_sim.bus import BusTiming, PerRowNoise
from rh2_sim.errors import ConfigError
from rh2_sim.planning import GaitPlan, plan_gait
from rh2_sim.simulation.batch_stepper import BatchStepper, MemberView
from rh2_sim.simulation.recording import Recording
from rh2_sim.walk.bodies import BodyRecorder
from rh2_sim.walk.config import WalkConfig
from rh2_sim.walk.falls import FallCriteria
from rh2_sim.walk.run import WalkResult, walk_setup
from rh2_sim.walk.sensors import SensorRecorder, sensor_generator

__all__ = ["run_walk_batch", "BatchJointRecorder"]


class BatchJointRecorder:
    """The joint recording of every member of a :class:`BatchStepper`, (n_tick, n_member,
    n_joint) per channel, filled in place; :meth:`result` gives member i's
    :class:`~rh2_sim.simulation.Recording` as the single loop's
    :class:`~rh2_sim.simulation.JointRecorder` would (rows up to its last recorded tick)."""

    def start(self, n_tick: int, stepper: BatchStepper) -> None:
        shape = (n_tick, *stepper.shape)
        self.stepper = stepper
        self.time_s = np.arange(n_tick) * stepper.cycle_s
        (self.link, self.encoder, self.motor, self.setpoint, self.current, self.u_m,
         self.spring) = (np.empty(shape) for _ in range(7))
        self.saturated = np.empty(shape, dtype=bool)
        self.ticks = np.zeros(stepper.n_member, dtype=int)
        """Ticks recorded per member."""

    def record(self, k: int, stepper: BatchStepper) -> None:
        self.link[k] = stepper.link_rad
        self.encoder[k] = stepper.encoder_rad
        np.divide(stepper.motor_position(), stepper.gear_ratio, out=self.motor[k])
        self.current[k] = stepper.current_a()
        self.u_m[k] = stepper.voltage_modulation
        self.spring[k] = stepper.spring_torque_nm()
        self.setpoint[k] = stepper.setpoint[0]
        self.saturated[k] = stepper.saturated
        self.ticks[stepper.active] = k + 1

    def result(self, i: int) -> Recording:
        """Member ``i``'s recording, shape (n_recorded, 1, n_joint)."""
        n = int(self.ticks[i])
        rows = slice(i, i + 1)
        time_s = self.time_s[:n].copy()
        shape = (n, 1, self.link.shape[2])
        reference = np.empty(shape)
        reference[:] = self.stepper.reference(
            np.broadcast_to(time_s[:, None, None], shape)).position_rad
        return Recording(
            time_s=time_s, reference_rad=reference,
            link_rad=self.link[:n, rows].copy(), encoder_rad=self.encoder[:n, rows].copy(),
            motor_rad=self.motor[:n, rows].copy(), setpoint_rad=self.setpoint[:n, rows].copy(),
            current_a=self.current[:n, rows].copy(),
            voltage_modulation=self.u_m[:n, rows].copy(),
            saturated=self.saturated[:n, rows].copy(),
            spring_torque_nm=self.spring[:n, rows].copy(), load_nm=np.zeros(shape),
            sample_valid=np.ones(shape, dtype=bool), command_delivered=np.ones(shape, dtype=bool))


def _check_batch(configs: Sequence[WalkConfig]) -> None:
    if not configs:
        raise ConfigError("a walk batch needs at least one walk")
    first = configs[0]
    for i, c in enumerate(configs):
        for name in ("controller", "robot", "physics_step_s", "settle_s", "gains_path"):
            if getattr(c, name) != getattr(first, name):
                raise ConfigError(f"walk {i} of the batch has {name} = {getattr(c, name)!r}, "
                                  f"walk 0 {getattr(first, name)!r}; a batch shares them")
        if c.scenario.timing != first.scenario.timing:
            raise ConfigError(f"walk {i} of the batch has another control timing than walk 0")
        if c.stabilizer_enabled or c.thermal is not None:
            raise ConfigError(f"walk {i} of the batch has the balance stabilizer or the "
                              "thermal model on; the batched walks replay the plan with the "
                              "paper's drives (run it alone with run_walk)")


def run_walk_batch(configs: Sequence[WalkConfig], plan: GaitPlan | None = None, *,
                   threads: int = 1, stop_on_fall: bool = True,
                   criteria: FallCriteria | None = None,
                   on_tick: Callable[[int, float], None] | None = None,
                   stop_s: float | None = None,
                   drive_scales: Sequence[Mapping[str, Mapping[str, float]] | None] | None
                   = None) -> list[WalkResult]:
    """Simulate the walks ``configs`` together on one ``plan`` (default: the first
    config's scenario's, which every walk then follows: the walks may differ in their
    ``[plant]``, ``[bus]`` delays and noise, disturbances and noise seed, not in their
    plan, controller, robot, gains, physics step or settle). ``threads``: native threads
    stepping the physics; ``stop_s`` as in :func:`~rh2_sim.walk.run_walk`.
    ``drive_scales[i]``: walk i's per-joint drive factors (as :func:`run_walk`'s).
    Returns one :class:`WalkResult` per config (``wall_time_s``: the whole batch's
    closed-loop time)."""
    _check_batch(configs)
    plan = plan_gait(configs[0].scenario) if plan is None else plan
    scales = list(drive_scales) if drive_scales is not None else [None] * len(configs)
    if len(scales) != len(configs):
        raise ConfigError(f"{len(scales)} drive scales for {len(configs)} walks")
    setups = [walk_setup(c, plan, s) for c, s in zip(configs, scales, strict=True)]
    first = setups[0]
    controller = first.gains.build(first.legs.joint_names)
    n_joint = first.legs.plant.shape[1]
    shape = (len(configs), n_joint)
    timing = BusTiming.build([s.bus for s in setups], shape, configs[0].physics_step_s)
    sigma = np.array([[s.bus.encoder_noise_rad] for s in setups], dtype=float)
    noise = PerRowNoise(sigma, [c.seed for c in configs])
    stepper = BatchStepper([s.legs.plant for s in setups], controller, first.reference,
                           timing, noise, pushes=[s.pushes for s in setups], threads=threads)
    criteria = criteria or FallCriteria()
    try:
        duration_s = first.duration_s if stop_s is None else min(first.duration_s,
                                                                           stop_s)
        n_tick = stepper.ticks_in(duration_s)
        stepper.reset([s.initial_qpos for s in setups])
        joints = BatchJointRecorder()
        joints.start(n_tick, stepper)
        # a member view stands in for the single walk's stepper (the recorders read it)
        views: list[Any] = [MemberView(stepper, i) for i in range(len(configs))]
        bodies = [BodyRecorder() for _ in configs]
        sensors = [SensorRecorder(c.scenario.sensors, sensor_generator(c.seed)) for c in configs]
        channels: list[Any] = [*bodies, *sensors]
        for recorder, view in zip(channels, views + views, strict=True):
            recorder.start(n_tick, view)
        tilt_limit = criteria.max_trunk_tilt_rad
        start = time.perf_counter()
        for k in range(n_tick):
            stepper.send(k)
            joints.record(k, stepper)
            fallen = []
            for i in stepper.active_members:
                bodies[i].record(k, views[i])
                sensors[i].record(k, views[i])
                b = bodies[i]
                if stop_on_fall and (b.tilt[k] > tilt_limit or b.foreign[k] >= 0):
                    fallen.append(i)
            if on_tick is not None:
                on_tick(k, stepper.t_s)
            if fallen:
                stepper.stop(fallen)
            if not stepper.active_members:
                break
            stepper.advance()
        wall = time.perf_counter() - start
    finally:
        stepper.close()
    results = []
    for i, (c, s) in enumerate(zip(configs, setups, strict=True)):
        rec = joints.result(i)
        index = np.clip(np.arange(rec.time_s.size) - c.settle_ticks, 0, plan.n_samples - 1)
        results.append(WalkResult(c, plan, s.gains, s.legs, rec, bodies[i].result(),
                                  sensors[i].result(), index, wall,
                                  bool(stepper.diverged[i].any())))
    return results
