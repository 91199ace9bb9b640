"""The walk study definition and one batch of it (runs in a worker process).

Walks are split into fixed batches of ``batch_size`` consecutive indices; batch k simulates
walks ``[k b, (k + 1) b)`` once per controller, all walks of a controller together
(:func:`rh2_sim.walk.batch.run_walk_batch`; one at a time with the stabilizer or a per-step
drive option, :attr:`WalkStudy.batched`). Walk i's draw comes from
:func:`~rh2_sim.studies.walk_study.sampling.draw_walk` by its index alone, and a walk in a
batch records what it records alone, so the results do not depend on the batch size's
grouping, the workers or interruptions.
"""

from __future__ import annotations

import json
import math
import traceback
from dataclasses import asdict, dataclass, field, fields, replace
from typing import Any

import numpy as np
import pyarrow as pa

from rh2_sim.errors import ConfigError
from rh2_sim.memory import release_freed_memory
from rh2_sim.params.disturbances import Push
from rh2_sim.planning import GaitPlan, Scenario, plan_gait
from rh2_sim.robot.registry import robot_entry
from rh2_sim.studies.batch_store import BatchedSamples
from rh2_sim.studies.benchmark import check_names
from rh2_sim.studies.walk_study.sampling import WalkDistribution, WalkDraw, draw_walk
from rh2_sim.walk.config import WalkConfig
from rh2_sim.walk.falls import FallCriteria
from rh2_sim.walk.phases import FEET
from rh2_sim.walk.run import WalkResult

__all__ = ["WalkStudy", "run_batch", "walk_configs", "single_support_s", "until_fall"]


@dataclass(frozen=True)
class WalkStudy(BatchedSamples):
    """Everything that determines a walk study's results."""

    scenario: Scenario
    samples: int = 1000
    seed: int = 0
    controllers: tuple[str, ...] = ("ipid",)
    batch_size: int = 16
    """Walks per batch (simulated together per controller); part of the identity."""
    distribution: WalkDistribution = field(default_factory=WalkDistribution)
    threads: int = 1
    """Native threads stepping a batch's physics (not part of the results' identity)."""
    max_duration_s: float | None = None
    """Simulate at most this long per walk [s] (None: the whole plan; tests)."""
    scenario_path: str = ""
    """Where the scenario was read (``--replay`` reads it again; not part of the
    identity: the scenario's content is)."""

    def __post_init__(self) -> None:
        object.__setattr__(self, "controllers", check_names(list(self.controllers)))
        for name in ("samples", "batch_size", "threads"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, int) or v < 1:
                raise ConfigError(f"{name} = {v!r} is invalid; allowed: an integer >= 1")
        if isinstance(self.seed, bool) or not isinstance(self.seed, int) or self.seed < 0:
            raise ConfigError(f"seed = {self.seed!r} is invalid; allowed: an integer >= 0")
        d = self.max_duration_s
        if d is not None and not 0 < d < math.inf:
            raise ConfigError(f"max_duration_s = {d!r} is invalid; allowed: a number > 0 (s)")

    @property
    def batched(self) -> bool:
        """True when a batch's walks are simulated together
        (:func:`~rh2_sim.walk.batch.run_walk_batch`: the plan replayed with the paper's
        drives); False when the scenario has the balance stabilizer on or a per-step drive
        option (load-dependent friction, quantised encoders), which the batched loop does
        not simulate: each walk of the batch then runs alone (:func:`~rh2_sim.walk.run_walk`)
        in its worker, stopped where the batch would stop it (:func:`until_fall`). The rows
        are the same either way; only the batched walks share their ticks' Python."""
        sc = self.scenario
        return not (sc.stabilizer.enabled_for(sc.kind)
                    or any(getattr(sc.plant, key) for key in _PER_STEP_OPTIONS))

    def manifest(self) -> dict:
        """JSON-ready definition (a resume must match it; ``threads`` excluded)."""
        d = {"scenario": json.loads(json.dumps(self.scenario.to_dict(), default=str)),
             "samples": self.samples, "seed": self.seed,
             "controllers": list(self.controllers), "batch_size": self.batch_size,
             "distribution": asdict(self.distribution),
             "max_duration_s": self.max_duration_s}
        return json.loads(json.dumps(d, default=str))


def single_support_s(plan: GaitPlan, settle_s: float) -> list[tuple[float, float]]:
    """The plan's single-support phases (one foot on the ground) in simulation time [s]."""
    gait = plan.gait
    ground = {f: gait.on_ground(f) for f in FEET}
    return [(settle_s + p.start_s, settle_s + p.stop_s) for i, p in enumerate(gait.phases)
            if ground[FEET[0]][i] != ground[FEET[1]][i] and p.stop_s > p.start_s]


def _draw(study: WalkStudy, index: int, plan: GaitPlan, base: WalkConfig) -> WalkDraw:
    sc = study.scenario
    return draw_walk(study.seed, index, study.distribution,
                     robot_entry(base.robot).joint_names,
                     (sc.bus.sensor_delay_s, sc.bus.actuator_delay_s), sc.bus.encoder_noise_rad,
                     base.physics_step_s, single_support_s(plan, base.settle_s))


def walk_configs(study: WalkStudy, index: int, controller: str,
                 plan: GaitPlan) -> tuple[WalkConfig, WalkDraw]:
    """Walk ``index``'s config under ``controller`` and its draw: the scenario with the
    drawn bus, payload, floor and push (the drive scales go to the plant builder); the
    scenario's other ``[plant]`` keys (stiffness and friction scales, backlash, the
    per-step drive options) stay the scenario's."""
    sc = study.scenario
    base = WalkConfig(scenario=sc, controller=controller)
    draw = _draw(study, index, plan, base)
    pushes = sc.disturbances
    if draw.push_force_n:
        pushes = (*pushes, Push(body="trunk", start_s=draw.push_start_s,
                                duration_s=study.distribution.push_duration_s,
                                force_n=(0.0, draw.push_force_n, 0.0)))
    scenario = replace(
        sc, bus=replace(sc.bus, sensor_delay_s=draw.sensor_delay_s,
                        actuator_delay_s=draw.actuator_delay_s,
                        encoder_noise_rad=draw.encoder_noise_rad),
        plant=replace(sc.plant, payload_kg=draw.payload_kg,
                      payload_offset_m=draw.payload_offset_m,
                      floor_friction=draw.floor_friction),
        disturbances=pushes)
    return WalkConfig(scenario=scenario, controller=controller,
                      noise_seed=draw.noise_seed % (2**31)), draw


_PER_STEP_OPTIONS = ("load_friction_coefficient", "link_encoder_counts_per_rev",
                     "motor_encoder_counts_per_rev")
"""The plant's drive options that need the state between physics steps (one walk at a
time: :attr:`WalkStudy.batched`)."""


def until_fall(result: WalkResult, criteria: FallCriteria | None = None) -> WalkResult:
    """``result`` up to and including the first tick at which the batched walks stop a
    walk (:func:`~rh2_sim.walk.batch.run_walk_batch` with ``stop_on_fall``: the trunk tilted
    beyond ``criteria.max_trunk_tilt_rad`` or a body other than a sole touching the floor),
    or whole if there is none: every per-tick array of its recordings cut there."""
    limit = (criteria or FallCriteria()).max_trunk_tilt_rad
    b = result.bodies
    fallen = (b.trunk_tilt_rad > limit) | (b.foreign_contact_body >= 0)
    if not fallen.any():
        return result
    n, total = int(np.argmax(fallen)) + 1, result.time_s.size

    def cut(rec):
        if rec is None:
            return None
        return replace(rec, **{f.name: getattr(rec, f.name)[:n] for f in fields(rec)
                               if isinstance(getattr(rec, f.name), np.ndarray)
                               and getattr(rec, f.name).ndim
                               and getattr(rec, f.name).shape[0] == total})

    temperature = result.winding_temperature_c
    return replace(result, joints=cut(result.joints), bodies=cut(result.bodies),
                   sensors=cut(result.sensors), stabilizer=cut(result.stabilizer),
                   plan_index=result.plan_index[:n],
                   winding_temperature_c=None if temperature is None else temperature[:n])


_PLANS: dict[str, GaitPlan] = {}


def study_plan(study: WalkStudy) -> GaitPlan:
    """The scenario's plan (planned once per process)."""
    key = json.dumps(study.scenario.to_dict(), default=str, sort_keys=True)
    if key not in _PLANS:
        _PLANS.clear()
        _PLANS[key] = plan_gait(study.scenario)
    return _PLANS[key]


def run_batch(study: WalkStudy, k: int) -> pa.Table:
    """Simulate batch ``k``: one row per (walk, controller), walk-major order. A batch that
    fails records why in every row of it (``error``), the study goes on. The batch's
    plants and recordings are freed and their memory given back to the system before
    returning (:func:`~rh2_sim.memory.release_freed_memory`), so that a worker's memory is
    one batch's, not growing with the batches it has run."""
    table = _simulate_batch(study, k)
    release_freed_memory()
    return table


def _simulate_batch(study: WalkStudy, k: int) -> pa.Table:
    from rh2_sim.studies.walk_study.metrics import nan_row, walk_row
    from rh2_sim.walk.batch import run_walk_batch

    plan = study_plan(study)
    idx = list(study.batch_indices(k))
    nan = nan_row(robot_entry(study.scenario.robot.name).joint_names)
    rows: dict[tuple[int, str], dict[str, Any]] = {}
    for controller in study.controllers:
        pairs = [walk_configs(study, i, controller, plan) for i in idx]
        configs, draws = [p[0] for p in pairs], [p[1] for p in pairs]
        try:
            if study.batched:
                results: list[Any] = run_walk_batch(
                    configs, plan, threads=study.threads, stop_s=study.max_duration_s,
                    drive_scales=[d.drive_scales for d in draws])
            else:
                results = [_alone(c, plan, study.max_duration_s, d.drive_scales)
                           for c, d in zip(configs, draws, strict=True)]
            metrics = []
            for r in results:
                if isinstance(r, Exception):  # a walk alone that failed (_alone)
                    metrics.append({**nan, "error": _why(r)})
                    continue
                try:
                    metrics.append({**walk_row(r), "error": ""})
                except Exception as exc:  # noqa: BLE001 - the row records why
                    metrics.append({**nan, "error": _why(exc)})
        except Exception as exc:  # noqa: BLE001 - a failing batch never stops the study
            metrics = [{**nan, "error": _why(exc)} for _ in idx]
        for i, c, d, m in zip(idx, configs, draws, metrics, strict=True):
            rows[(i, controller)] = {"walk": i, "controller": controller, "batch": k,
                                     "noise_seed": c.seed, **d.values(), **m}
    ordered = [rows[(i, c)] for i in idx for c in study.controllers]
    cols: dict[str, Any] = {name: [r[name] for r in ordered] for name in ordered[0]}
    for name, values in cols.items():
        if name not in ("controller", "error", "fall_criterion") \
                and not isinstance(values[0], bool):
            cols[name] = np.asarray(values, dtype=np.int64 if name in
                                    ("walk", "batch", "noise_seed") else float)
    return pa.table(cols)


def _alone(config: WalkConfig, plan: GaitPlan, stop_s: float | None,
           drive_scales) -> WalkResult | Exception:
    """One walk the batched loop cannot simulate, alone, cut at its fall; or why it
    failed (its row records it; the other walks of the batch go on)."""
    from rh2_sim.walk import run_walk

    try:
        return until_fall(run_walk(config, plan, stop_s=stop_s, drive_scales=drive_scales))
    except Exception as exc:  # noqa: BLE001 - the row records why
        return exc


def _why(exc: BaseException) -> str:
    frame = traceback.extract_tb(exc.__traceback__)[-1] if exc.__traceback__ else None
    where = f" ({frame.filename.rsplit('/', 1)[-1]}:{frame.lineno})" if frame else ""
    return f"{type(exc).__name__}: {exc}{where}".splitlines()[0]
