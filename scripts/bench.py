"""Performance suite: every figure a ratio against a reference measured in the same run.

    python scripts/bench.py [--repeats 5] [--json bench.json] [--scaling-duration 1.0]
                            [--only walk,profile,steps,joint,mc,scaling,mc_steps,walk_physics]

Sections (``bench.json`` keys):

- ``walk``: the default walk's closed loop (``rh2-sim walk``, i-PID) against bare MuJoCo
  stepping the same compiled model from the same initial state for the same number of
  steps, in the same chunks (one ``mj_step(m, d, n)`` per control tick) with constant
  controls (the reset command): the physical limit of this design. Wall and CPU time,
  median over repeats of the per-repeat ratio; every controller's walk too;
  ``batch_of_one_overhead_vs_bare_cpu``: the same walk through the batched loop
  (:func:`rh2_sim.walk.batch.run_walk_batch` with one walk, one thread) against the same
  bare run.
- ``walk_batch``: many paper steps (i-PID), each with its own draw (bus delays and noise,
  payload, floor friction, spring and friction scales), simulated together
  (:func:`rh2_sim.walk.batch.run_walk_batch`) against bare MuJoCo stepping the same models
  from the same initial states for the same ticks in the same threads with held controls:
  ``throughput_vs_bare`` (walk-seconds per CPU-second over the same for bare MuJoCo, both
  on 2 threads), ``thread_scaling`` (walk-seconds per wall-second, 2 threads over 1),
  ``speedup_vs_one_at_a_time`` (the batch on 2 threads against ``run_walk`` one by one
  on a subset, planning excluded, wall time; ``_cpu``: per CPU-second, which a changing
  machine load moves less), ``peak_memory_gb`` (the process's peak RSS); and what the
  machine gave ``thread_scaling``, from the same run: ``bare_cpu_per_step_2_over_1``,
  ``thread_scaling_if_python_serial`` (Amdahl: the batch's Python serial, plus bare
  MuJoCo's own 2-thread time) and ``spin_scaling`` (pure Python in 2 processes over 1;
  ``scripts/thread_scaling.py`` takes the models apart further).
- ``walk_physics``: the default walk with the four actuator options of issue 17 at the
  documented realistic values (thermal on at 25 °C, load friction μ = 0.05, 17-bit link and
  2000-count motor encoders on every joint, backlash 3e-4 rad) against the same walk with
  them off (``overhead_vs_walk``, CPU) and against bare MuJoCo on its model
  (``overhead_vs_bare_cpu``), in the same run; its tracking and winding temperatures too.
- ``profile``: cProfile of one walk; the closed loop's time split by what it calls
  (MuJoCo, controllers, reference, bus/recording, loop overhead).
- ``steps``: walk time and tracking metrics against the physics step (convergence table).
- ``joint``, ``mc``, ``scaling``: the single-joint comparison and the Monte Carlo study,
  through ``scripts/bench_joint.py`` and ``scripts/bench_montecarlo.py``.
- ``mc_steps``: the Monte Carlo study's numerics (physics step, integrator) against a
  0.05 ms implicitfast reference on the same samples: the per-sample change of J_tot and
  the change of the study's outputs (convergence table of the study's speed-up).

The machine's load is recorded with every run: the figures are ratios so that a busy
machine slows numerator and reference alike, and CPU times are given beside wall times.
"""

from __future__ import annotations

import argparse
import cProfile
import json
import os
import platform
import pstats
import re
import statistics
import subprocess
import sys
import time
from pathlib import Path

import mujoco
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
SCENARIO = ROOT / "gaits" / "acyclic_step.toml"
WALK_RTF_TARGET = 5.0
WALK_OVERHEAD_TARGET = 2.0
MC_WALL_TARGET_S = 60.0
MC_SPEEDUP_TARGET = 10.0
STEPS_S = (0.00005, 0.0001, 0.0002, 0.0004)
"""Physics steps of the convergence table [s]: each must divide the 2.4 ms cycle and the
2 ms and 4 ms bus delays (0.4 ms is the largest that does)."""
STEP_TOLERANCE_DEG = 0.02
"""A physics step is acceptable while every joint's maneuver max |e| moves less than this
from the finest step's [deg]."""
MC_NUMERICS = (("0.05 ms implicitfast", 5e-5, "implicitfast"),
               ("0.1 ms implicitfast", 1e-4, "implicitfast"),
               ("0.1 ms euler", 1e-4, "euler"),
               ("0.2 ms implicitfast", 2e-4, "implicitfast"),
               ("0.2 ms euler", 2e-4, "euler"),
               ("0.4 ms euler", 4e-4, "euler"))
"""Monte Carlo numerics compared (the first is the reference; 0.1 ms implicitfast is the
single-joint benchmark's, 0.2 ms euler the study's default)."""
MC_VALID_TOLERANCE = 0.01
"""The study's numerics may move a controller's valid fraction by at most 1 percentage
point: below the sampling error of a 1000-sample study (1.4 points at p = 0.7)."""
MC_MEDIAN_TOLERANCE = 0.02
"""... and its median J_tot by at most 2 % (relative)."""


def _plan():
    from rh2_sim.planning import load_scenario, plan_gait

    scenario = load_scenario(SCENARIO)
    return scenario, plan_gait(scenario)


def _timed_walk(config, plan):
    """run_walk with the closed loop's CPU time measured too: (result, wall_s, cpu_s)."""
    import rh2_sim.walk.run as walk_run

    cpu = []
    loop = walk_run.run_closed_loop

    def timed(*args, **kwargs):
        t0 = time.process_time()
        out = loop(*args, **kwargs)
        cpu.append(time.process_time() - t0)
        return out

    walk_run.run_closed_loop = timed
    try:
        result = walk_run.run_walk(config, plan)
    finally:
        walk_run.run_closed_loop = loop
    return result, result.wall_time_s, cpu[0]


def _batch_of_one_cpu(config, plan) -> float:
    """CPU time [s] of the same walk through the batched loop
    (:func:`rh2_sim.walk.batch.run_walk_batch`, one walk, one thread), from its first
    tick to its results (its setup excluded, as the single walk's)."""
    from rh2_sim.walk.batch import run_walk_batch

    stamp = []

    def first_tick(k, t):
        if k == 0:
            stamp.append(time.process_time())

    run_walk_batch([config], plan, threads=1, on_tick=first_tick)
    return time.process_time() - stamp[0]


def _bare(result, plan) -> tuple[float, float]:
    """Bare MuJoCo on the walk's model: same start, same steps and chunks, constant
    controls. Returns (wall_s, cpu_s)."""
    from rh2_sim.walk.legs import DEFAULT_SINK_M

    legs, cfg = result.legs, result.config
    cols = [plan.joint_names.index(n) for n in legs.joint_names]
    qpos = legs.qpos_from_plan(plan.configuration[0], plan.q_rad[0, cols], DEFAULT_SINK_M)
    plant = legs.plant
    plant.reset(plan.q_rad[0, cols][None], qpos=qpos)
    m, d = plant.model, plant.data
    n_tick = result.time_s.size
    cyc = round(cfg.scenario.timing.control_dt_s / m.opt.timestep)
    w0, c0 = time.perf_counter(), time.process_time()
    for _ in range(n_tick):
        mujoco.mj_step(m, d, cyc)
    return time.perf_counter() - w0, time.process_time() - c0


def bench_walk(repeats: int) -> dict:
    from rh2_sim.control import CONTROLLER_NAMES
    from rh2_sim.walk import WalkConfig

    scenario, plan = _plan()
    rows, batch_of_one = [], []
    for _ in range(repeats):
        result, wall, cpu = _timed_walk(WalkConfig(scenario=scenario), plan)
        bare_wall, bare_cpu = _bare(result, plan)
        rows.append((wall, cpu, bare_wall, bare_cpu))
        batch_of_one.append(_batch_of_one_cpu(WalkConfig(scenario=scenario), plan) / bare_cpu)
    wall, cpu, bare_wall, bare_cpu = (np.array(c) for c in zip(*rows, strict=True))
    sim_s = result.sim_time_s
    out = {
        "controller": result.config.controller,
        "sim_time_s": sim_s,
        "physics_steps": int(round(sim_s / result.legs.model.opt.timestep)),
        "repeats": repeats,
        "wall_s": float(np.median(wall)), "cpu_s": float(np.median(cpu)),
        "bare_wall_s": float(np.median(bare_wall)), "bare_cpu_s": float(np.median(bare_cpu)),
        "realtime_factor": float(np.median(sim_s / wall)),
        "realtime_factor_cpu": float(np.median(sim_s / cpu)),
        "bare_realtime_factor": float(np.median(sim_s / bare_wall)),
        "overhead_vs_bare": float(np.median(wall / bare_wall)),
        "overhead_vs_bare_cpu": float(np.median(cpu / bare_cpu)),
        "batch_of_one_overhead_vs_bare_cpu": float(np.median(batch_of_one)),
        "targets": {"realtime_factor_min": WALK_RTF_TARGET,
                    "overhead_vs_bare_max": WALK_OVERHEAD_TARGET},
    }
    per = {}
    for name in CONTROLLER_NAMES:
        cfg = WalkConfig(scenario=scenario, controller=name)
        got = [_timed_walk(cfg, plan) for _ in range(max(2, repeats // 2))]
        res = got[0][0]
        bare_cpu = _bare(res, plan)[1]
        cpu = statistics.median(g[2] for g in got)
        per[name] = {"cpu_s": cpu, "realtime_factor_cpu": res.sim_time_s / cpu,
                     "overhead_vs_bare_cpu": cpu / bare_cpu}
    out["controllers"] = per
    return out


WALK_BATCH_THROUGHPUT_TARGET = 0.75
WALK_BATCH_SCALING_TARGET = 1.7


def _walk_batch_configs(scenario, n: int, seed: int = 0):
    """``n`` paper steps with their own draws (uniform): T_sc, T_ca within ±20 % (rounded
    to the physics step by the walk), encoder noise σ within ±50 %, payload 0–3 kg at a
    random trunk offset (±5 cm), floor friction 0.6–1.0, spring stiffness and friction
    scales within ±10 % and ±30 %, and a noise seed each."""
    from dataclasses import replace

    from rh2_sim.params.disturbances import PlantErrors
    from rh2_sim.walk import WalkConfig

    rng = np.random.default_rng(seed)
    step = 0.0002
    bus = scenario.bus
    configs = []
    for i in range(n):
        sc_s = round(bus.sensor_delay_s * rng.uniform(0.8, 1.2) / step) * step
        ca_s = round(bus.actuator_delay_s * rng.uniform(0.8, 1.2) / step) * step
        errors = PlantErrors(payload_kg=float(rng.uniform(0.0, 3.0)),
                             payload_offset_m=tuple(float(x) for x in
                                                    rng.uniform(-0.05, 0.05, 3)),
                             floor_friction=float(rng.uniform(0.6, 1.0)),
                             stiffness_scale=float(rng.uniform(0.9, 1.1)),
                             friction_scale=float(rng.uniform(0.7, 1.3)))
        sc = replace(scenario, plant=errors, bus=replace(
            bus, sensor_delay_s=sc_s, actuator_delay_s=ca_s,
            encoder_noise_rad=bus.encoder_noise_rad * float(rng.uniform(0.5, 1.5))))
        configs.append(WalkConfig(scenario=sc, noise_seed=1000 + i))
    return configs


def _bare_batch(results, plan, threads: int) -> tuple[float, float]:
    """Bare MuJoCo on the batch's models: each from its walk's initial state, for the
    ticks its walk ran, one ``mj_step(m, d, n)`` per tick and model, the models split into
    ``threads`` contiguous chunks stepped on native threads, controls held at the reset
    command. Returns (wall_s, cpu_s)."""
    from concurrent.futures import ThreadPoolExecutor

    from rh2_sim.walk.legs import DEFAULT_SINK_M

    plants, ticks = [], []
    for r in results:
        legs = r.legs
        cols = [plan.joint_names.index(n) for n in legs.joint_names]
        qpos = legs.qpos_from_plan(plan.configuration[0], plan.q_rad[0, cols], DEFAULT_SINK_M)
        legs.plant.reset(plan.q_rad[0, cols][None], qpos=qpos)
        plants.append(legs.plant)
        ticks.append(r.time_s.size)
    cyc = round(results[0].config.scenario.timing.control_dt_s
                / plants[0].model.opt.timestep)
    ticks = np.array(ticks)

    def chunk(members):
        for i in members:
            mujoco.mj_step(plants[i].model, plants[i].data, cyc)

    pool = ThreadPoolExecutor(threads - 1) if threads > 1 else None
    w0, c0 = time.perf_counter(), time.process_time()
    for k in range(int(ticks.max())):
        members = [int(i) for i in np.flatnonzero(ticks > k)]
        n = min(threads, len(members))
        bounds = [round(j * len(members) / n) for j in range(n + 1)]
        parts = [members[a:b] for a, b in zip(bounds[:-1], bounds[1:], strict=True)]
        futures = [pool.submit(chunk, p) for p in parts[1:]] if pool else []
        chunk(parts[0])
        for f in futures:
            f.result()
    out = time.perf_counter() - w0, time.process_time() - c0
    if pool:
        pool.shutdown()
    return out


def _walk_batch_scaling_context(r1: dict, r2: dict) -> dict:
    """What the machine gave ``thread_scaling`` in this run (``r1``, ``r2``: the 1- and
    2-thread rows), and a pure-Python probe:

    - ``bare_cpu_per_step_2_over_1``: bare MuJoCo's CPU time on 2 threads over 1 (1.0: the
      two vCPUs do not slow each other; above: they share a host core, cache or memory
      bandwidth, or the host runs other work beside them, and 2 threads cannot give 2x);
    - ``thread_scaling_if_python_serial``: the batch's 1-thread wall time over its Python
      part (loop minus bare) plus bare MuJoCo's 2-thread wall time: the scaling if none of
      the batch's Python ran in parallel (Amdahl; a lower bound, each thread's own
      stepping loop does run in parallel);
    - ``spin_scaling``: a pure-Python loop in 2 processes against 1
      (``scripts/thread_scaling.py``): 2.0 on two independent idle cores."""
    from thread_scaling import spin_scaling

    serial = r1["loop_wall_s"] - r1["bare_wall_s"]
    return {"bare_cpu_per_step_2_over_1": r2["bare_cpu_s"] / r1["bare_cpu_s"],
            "thread_scaling_if_python_serial": r1["loop_wall_s"] / (serial + r2["bare_wall_s"]),
            "spin_scaling": spin_scaling()["scaling"]}


def bench_walk_batch(walks: int, subset: int) -> dict:
    import resource

    from rh2_sim.walk.batch import run_walk_batch

    scenario, plan = _plan()
    configs = _walk_batch_configs(scenario, walks)
    rows = {}
    for threads in (1, 2):
        stamp = []

        def first_tick(k, t, stamp=stamp):
            if k == 0:
                stamp.append(time.process_time())

        results = run_walk_batch(configs, plan, threads=threads, on_tick=first_tick)
        loop_cpu = time.process_time() - stamp[0]  # the closed loop (and the results)
        loop_wall = results[0].wall_time_s
        walk_s = float(sum(r.sim_time_s for r in results))
        bare_wall, bare_cpu = _bare_batch(results, plan, threads)
        full = max(r.time_s.size for r in results)
        rows[threads] = dict(loop_cpu_s=loop_cpu, loop_wall_s=loop_wall, walk_s=walk_s,
                             bare_wall_s=bare_wall, bare_cpu_s=bare_cpu,
                             stopped=sum(r.time_s.size < full for r in results))
        print(f"  {threads} thread(s): loop {loop_wall:.1f} s wall / {loop_cpu:.1f} s CPU, "
              f"bare {bare_wall:.1f} s wall / {bare_cpu:.1f} s CPU", flush=True)
    one = [_timed_walk(c, plan) for c in configs[:subset]]  # (result, wall, cpu)
    one_walk_s = sum(r.sim_time_s for r, _, _ in one)
    one_walk_s_per_s = one_walk_s / sum(w for _, w, _ in one)
    one_walk_s_per_cpu_s = one_walk_s / sum(c for _, _, c in one)
    r1, r2 = rows[1], rows[2]
    thr = {t: r["walk_s"] / r["loop_cpu_s"] for t, r in rows.items()}
    bare_thr = {t: r["walk_s"] / r["bare_cpu_s"] for t, r in rows.items()}
    wall_thr = {t: r["walk_s"] / r["loop_wall_s"] for t, r in rows.items()}
    return {
        "walks": walks, "controller": configs[0].controller,
        "walk_seconds": r2["walk_s"],
        "threads": {str(t): {k: round(v, 3) for k, v in r.items()} for t, r in rows.items()},
        "walk_s_per_cpu_s": thr[2], "bare_walk_s_per_cpu_s": bare_thr[2],
        "throughput_vs_bare": thr[2] / bare_thr[2],
        "throughput_vs_bare_1_thread": thr[1] / bare_thr[1],
        "walk_s_per_wall_s": {str(t): v for t, v in wall_thr.items()},
        "thread_scaling": wall_thr[2] / wall_thr[1],
        "bare_thread_scaling": r1["bare_wall_s"] / r2["bare_wall_s"],
        "one_at_a_time": {"walks": len(one), "walk_s_per_wall_s": one_walk_s_per_s,
                          "walk_s_per_cpu_s": one_walk_s_per_cpu_s},
        "speedup_vs_one_at_a_time": wall_thr[2] / one_walk_s_per_s,
        "speedup_vs_one_at_a_time_cpu": thr[2] / one_walk_s_per_cpu_s,
        "peak_memory_gb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1e6,
        **_walk_batch_scaling_context(r1, r2),
        "targets": {"throughput_vs_bare_min": WALK_BATCH_THROUGHPUT_TARGET,
                    "thread_scaling_min": WALK_BATCH_SCALING_TARGET},
    }


REALISTIC_LINK_COUNTS = 2 ** 17
"""17-bit absolute link encoders (docs/reproduction.md, issue 17's realistic set)."""
REALISTIC_MOTOR_COUNTS = 2000
"""500-line quadrature motor encoders decoded x4."""
REALISTIC_LOAD_FRICTION = 0.05
"""μ of Eq. 3: 5 % of the transmitted torque."""
REALISTIC_BACKLASH_RAD = 3e-4
"""Harmonic Drive class backlash on every joint [rad, joint side]."""
REALISTIC_AMBIENT_C = 25.0
"""Thermal model on, ambient and start at 25 °C."""


def realistic_config(scenario):
    """The walk of ``scenario`` with all four actuator options of issue 17 at the
    documented realistic values: the scenario's ``[plant]`` keys (as in
    ``gaits/acyclic_step_real_actuators.toml``) and the thermal model on."""
    from dataclasses import replace

    from rh2_sim.params.thermal import ThermalConditions
    from rh2_sim.walk import WalkConfig

    plant = replace(scenario.plant, load_friction_coefficient=REALISTIC_LOAD_FRICTION,
                    backlash_rad=REALISTIC_BACKLASH_RAD,
                    link_encoder_counts_per_rev=REALISTIC_LINK_COUNTS,
                    motor_encoder_counts_per_rev=REALISTIC_MOTOR_COUNTS)
    return WalkConfig(scenario=replace(scenario, plant=plant),
                      thermal=ThermalConditions(ambient_c=REALISTIC_AMBIENT_C))


def bench_walk_physics(repeats: int) -> dict:
    """The default walk with all four actuator options at the realistic values against the
    same walk with them off and against bare MuJoCo on the realistic walk's model, in the
    same run (median over repeats of the per-repeat ratios; CPU time of the closed loop)."""
    from rh2_sim.walk import WalkConfig
    from rh2_sim.walk.metrics import summarize

    scenario, plan = _plan()
    off_cfg, on_cfg = WalkConfig(scenario=scenario), realistic_config(scenario)
    rows = []
    for _ in range(repeats):
        _, off_wall, off_cpu = _timed_walk(off_cfg, plan)
        result, wall, cpu = _timed_walk(on_cfg, plan)
        bare_wall, bare_cpu = _bare(result, plan)
        rows.append((wall, cpu, off_wall, off_cpu, bare_wall, bare_cpu))
    wall, cpu, off_wall, off_cpu, bare_wall, bare_cpu = (np.array(c)
                                                         for c in zip(*rows, strict=True))
    s = summarize(result)
    joints = s["joints"]
    sim_s = result.sim_time_s
    return {
        "options": {"thermal_ambient_c": REALISTIC_AMBIENT_C,
                    "load_friction_coefficient": REALISTIC_LOAD_FRICTION,
                    "link_encoder_counts_per_rev": REALISTIC_LINK_COUNTS,
                    "motor_encoder_counts_per_rev": REALISTIC_MOTOR_COUNTS,
                    "backlash_rad": REALISTIC_BACKLASH_RAD},
        "sim_time_s": sim_s, "repeats": repeats,
        "wall_s": float(np.median(wall)), "cpu_s": float(np.median(cpu)),
        "walk_wall_s": float(np.median(off_wall)), "walk_cpu_s": float(np.median(off_cpu)),
        "bare_wall_s": float(np.median(bare_wall)), "bare_cpu_s": float(np.median(bare_cpu)),
        "realtime_factor_cpu": float(np.median(sim_s / cpu)),
        "overhead_vs_walk": float(np.median(cpu / off_cpu)),
        "overhead_vs_walk_wall": float(np.median(wall / off_wall)),
        "overhead_vs_bare_cpu": float(np.median(cpu / bare_cpu)),
        "overhead_vs_bare": float(np.median(wall / bare_wall)),
        "targets": {"realtime_factor_min": WALK_RTF_TARGET,
                    "overhead_vs_bare_max": WALK_OVERHEAD_TARGET},
        "fell": s["fell"],
        "ankle_max_abs_error_deg": max(v["max_abs_error_deg"] for k, v in joints.items()
                                       if "ankle" in k),
        "knee_max_abs_error_deg": max(v["max_abs_error_deg"] for k, v in joints.items()
                                      if "knee" in k),
        "max_abs_spring_torque_nm": max(v["max_abs_spring_torque_nm"]
                                        for v in joints.values()),
        "peak_winding_temperature_c": {k: v["peak_winding_temperature_c"]
                                       for k, v in joints.items()},
    }


_CATEGORIES = (
    ("mujoco", ("mujoco", "plant/plant.py:step")),
    ("controller", ("rh2_sim/control/", "rh2_sim/estimation/")),
    ("reference", ("walk/reference.py",)),
    ("bus_recording", ("bus.py", "plant/plant.py", "walk/bodies.py", "simulation/loop.py:",
                       "simulation/stepper.py:", "simulation/recorders.py:")),
)
_STEPPER_TICK = ("tick", "send", "advance")
"""ClosedLoopStepper methods that are the loop itself (with run_closed_loop)."""


def _category(where: str) -> str:
    for name, keys in _CATEGORIES:
        if any(k in where for k in keys):
            return name
    return "python_overhead"


def bench_profile(controller: str = "ipid") -> dict:
    """Split the closed loop's time (run_closed_loop and the stepper's tick) by what it
    calls directly (cProfile)."""
    from rh2_sim.walk import WalkConfig, run_walk

    scenario, plan = _plan()
    cfg = WalkConfig(scenario=scenario, controller=controller)
    run_walk(cfg, plan)  # warm
    prof = cProfile.Profile()
    prof.enable()
    run_walk(cfg, plan)
    prof.disable()
    stats = pstats.Stats(prof).stats
    loop_key = next(k for k in stats if k[0].endswith("simulation/loop.py")
                    and k[2] == "run_closed_loop")
    # the loop is run_closed_loop and the stepper's tick methods: their own lines are the
    # loop body; what they call is split by category
    loop_keys = {loop_key} | {k for k in stats if k[0].endswith("simulation/stepper.py")
                              and k[2] in _STEPPER_TICK}
    total = stats[loop_key][3]
    shares = {name: 0.0 for name, _ in _CATEGORIES}
    shares["python_overhead"] = sum(stats[k][2] for k in loop_keys)
    callees = []
    for key, (_, _, _, _, callers) in stats.items():
        if key in loop_keys:
            continue
        ct = sum(callers[k][3] for k in loop_keys if k in callers)
        if ct:
            where = f"{key[0]}:{key[2]}".replace(os.sep, "/")
            cat = "python_overhead" if "numpy" in where else _category(where)
            shares[cat] += ct
            callees.append((ct, where.split("site-packages/")[-1].split("rh2_sim/")[-1], cat))
    callees.sort(reverse=True)
    return {
        "controller": controller, "profiled_loop_s": total,
        "shares": {k: v / total for k, v in shares.items()},
        "top_callees": [{"function": w, "category": c, "share": t / total}
                        for t, w, c in callees[:12]],
        "note": "cProfile adds a fixed cost per Python call, so Python-heavy parts are "
                "over-weighted against mj_step; shares, not absolute times",
    }


def bench_steps(repeats: int) -> dict:
    from rh2_sim.walk import WalkConfig
    from rh2_sim.walk.metrics import summarize

    scenario, plan = _plan()
    rows = {}
    for dt in STEPS_S:
        cfg = WalkConfig(scenario=scenario, physics_step_s=dt)
        got = [_timed_walk(cfg, plan) for _ in range(repeats)]
        res = got[0][0]
        s = summarize(res)
        rows[f"{dt:g}"] = {
            "physics_step_s": dt,
            "cpu_s": statistics.median(g[2] for g in got),
            "realtime_factor_cpu": res.sim_time_s / statistics.median(g[2] for g in got),
            "fell": s["fell"],
            "max_abs_error_deg": {j: v["max_abs_error_deg"] for j, v in s["joints"].items()},
            "rms_error_deg": {j: v["rms_error_deg"] for j, v in s["joints"].items()},
            "foot_max_abs_error_m": s["foot"]["max_abs_error_m"],
        }
    ref = rows[f"{STEPS_S[0]:g}"]
    for row in rows.values():
        row["max_change_vs_finest_deg"] = max(
            abs(row["max_abs_error_deg"][j] - ref["max_abs_error_deg"][j])
            for j in ref["max_abs_error_deg"])
        row["within_tolerance"] = (row["max_change_vs_finest_deg"] < STEP_TOLERANCE_DEG
                                   and row["fell"] == ref["fell"])
    return {"tolerance_deg": STEP_TOLERANCE_DEG, "reference_step_s": STEPS_S[0],
            "rows": rows}


def _run_script(args: list[str]) -> str:
    proc = subprocess.run([sys.executable, *args], cwd=ROOT, capture_output=True, text=True,
                          check=True)
    return proc.stdout


def bench_joint(repeats: int) -> dict:
    """``scripts/bench_joint.py``: the six-controller comparison vs bare mj_step."""
    text = _run_script(["scripts/bench_joint.py", "--repeats", str(repeats)])
    head = re.search(r"(\d+) controllers x ([\d.]+) s simulated \((\d+) physics steps\)", text)
    full = float(re.search(r"full comparison\s*:\s*([\d.]+) s", text).group(1))
    bare = float(re.search(r"bare mj_step\s*:\s*([\d.]+) s", text).group(1))
    n_ctrl, sim_s, steps = int(head.group(1)), float(head.group(2)), int(head.group(3))
    ticks = round(sim_s / 0.0024)
    return {"controllers": n_ctrl, "sim_time_s": sim_s, "physics_steps": steps,
            "wall_s": full, "bare_wall_s": bare, "overhead_vs_bare": full / bare,
            "joint_seconds_per_s": n_ctrl * sim_s / full,
            "tick_samples_per_s": n_ctrl * ticks / full, "repeats": repeats}


def _mc(samples: int, extra: list[str]) -> dict:
    text = _run_script(["scripts/bench_montecarlo.py", "--samples", str(samples), *extra])
    out = json.loads(text[text.index("{"):])
    out.pop("summary", None)
    out.pop("out", None)
    return out


def bench_mc() -> dict:
    out = _mc(1000, [])
    out["targets"] = {"wall_s_max": MC_WALL_TARGET_S,
                      "speedup_vs_one_at_a_time_min": MC_SPEEDUP_TARGET}
    return out


def bench_scaling(duration_s: float) -> dict:
    rows = {}
    for n in (10, 100, 1000, 10000):
        got = _mc(n, ["--duration", str(duration_s), "--pre-roll", "0", "--baseline-samples",
                      "1"])
        rows[str(n)] = {"samples": n, "wall_s": got["wall_s"],
                        "per_sample_ms": 1e3 * got["wall_s"] / n,
                        "peak_memory_gb": got["peak_memory_gb"]}
    return {"simulated_s_per_run": duration_s, "rows": rows}


def bench_mc_steps(samples: int) -> dict:
    """The study's batch (``run_batch``) under each of :data:`MC_NUMERICS`, same samples;
    each as the study runs it (drawn delays rounded to its step)."""
    from rh2_sim.studies.joint_case_setup import controller_setup
    from rh2_sim.studies.robustness.study import McStudy, run_batch
    from rh2_sim.studies.scenario import load_scenario

    scenario = load_scenario("feasible")
    names = ("pidff", "ipid")
    gains, model, _ = controller_setup(scenario, names)
    rows, ref_j, ref_stats, ref_cpu = {}, {}, {}, None
    for label, step, integrator in MC_NUMERICS:
        study = McStudy(samples=samples, controllers=names, batch_size=samples,
                        bus=scenario.bus, pre_roll_s=scenario.pre_roll_s,
                        duration_s=scenario.duration_s, gains=gains, pidff_model=model,
                        physics_step_s=step, integrator=integrator)
        t0 = time.process_time()
        table = run_batch(study, 0)
        cpu = time.process_time() - t0
        ref_cpu = cpu if ref_cpu is None else ref_cpu
        row = {"physics_step_s": step, "integrator": integrator, "cpu_s": cpu,
               "speedup_vs_reference": ref_cpu / cpu, "controllers": {}}
        which = table["controller"].to_numpy(zero_copy_only=False)
        for name in names:
            mine = which == name
            j = table["j_tot"].to_numpy()[mine]
            valid = j <= study.valid_j_tot
            stats = {"valid_fraction": float(valid.mean()), "median_j_tot": float(np.median(j)),
                     "p95_j_tot": float(np.quantile(j, 0.95)),
                     "diverged": int(table["diverged"].to_numpy()[mine].sum())}
            j_ref = ref_j.setdefault(name, j)
            ref = ref_stats.setdefault(name, stats)
            finite = np.isfinite(j) & np.isfinite(j_ref)
            rel = np.abs(j[finite] - j_ref[finite]) / j_ref[finite]
            stats.update(
                rel_change_median=float(np.median(rel)),
                rel_change_p95=float(np.quantile(rel, 0.95)),
                rel_change_max=float(rel.max()),
                validity_flips=int(np.sum(valid != (j_ref <= study.valid_j_tot))),
                valid_fraction_change=stats["valid_fraction"] - ref["valid_fraction"],
                median_j_tot_change=stats["median_j_tot"] / ref["median_j_tot"] - 1.0)
            stats["within_tolerance"] = (
                abs(stats["valid_fraction_change"]) <= MC_VALID_TOLERANCE
                and abs(stats["median_j_tot_change"]) <= MC_MEDIAN_TOLERANCE)
            row["controllers"][name] = stats
        rows[label] = row
        print(f"  {label}: {cpu:.1f} s CPU", flush=True)
    return {"samples": samples, "controllers": list(names), "reference": MC_NUMERICS[0][0],
            "tolerance": {"valid_fraction": MC_VALID_TOLERANCE,
                          "median_j_tot_relative": MC_MEDIAN_TOLERANCE},
            "rows": rows}


def _machine() -> dict:
    load = os.getloadavg()
    return {"python": platform.python_version(), "mujoco": mujoco.__version__,
            "numpy": np.__version__, "cores": os.cpu_count(),
            "load_average_1_5_15": [round(x, 2) for x in load],
            "OPENBLAS_CORETYPE": os.environ.get("OPENBLAS_CORETYPE"),
            "date": time.strftime("%Y-%m-%d %H:%M:%S")}


SECTIONS = ("walk", "walk_batch", "profile", "steps", "joint", "mc", "scaling", "mc_steps",
            "walk_physics")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--only", default=",".join(SECTIONS))
    ap.add_argument("--json", type=Path, default=ROOT / "bench.json")
    ap.add_argument("--scaling-duration", type=float, default=1.0, metavar="S",
                    help="simulated seconds per Monte Carlo run in the scaling curve")
    ap.add_argument("--walk-batch-walks", type=int, default=64, metavar="N",
                    help="walks of the walk_batch section (default: 64)")
    ap.add_argument("--walk-batch-subset", type=int, default=4, metavar="N",
                    help="walks run one at a time for walk_batch's speed-up (default: 4)")
    ap.add_argument("--mc-steps-samples", type=int, default=100, metavar="N",
                    help="samples of the Monte Carlo numerics table (mc_steps)")
    args = ap.parse_args()
    only = args.only.split(",")
    bad = sorted(set(only) - set(SECTIONS))
    if bad:
        ap.error(f"unknown section(s) {bad}; choose from: {', '.join(SECTIONS)}")
    doc = json.loads(args.json.read_text()) if args.json.is_file() else {}
    runners = {"walk": lambda: bench_walk(args.repeats),
               "walk_batch": lambda: bench_walk_batch(args.walk_batch_walks,
                                                      args.walk_batch_subset),
               "profile": bench_profile,
               "steps": lambda: bench_steps(max(1, args.repeats // 2)),
               "joint": lambda: bench_joint(max(1, args.repeats // 2)), "mc": bench_mc,
               "scaling": lambda: bench_scaling(args.scaling_duration),
               "mc_steps": lambda: bench_mc_steps(args.mc_steps_samples),
               "walk_physics": lambda: bench_walk_physics(args.repeats)}
    for name in only:
        t0 = time.perf_counter()
        machine = _machine()
        doc[name] = {**runners[name](), "machine": machine}
        print(f"{name}: done in {time.perf_counter() - t0:.1f} s", flush=True)
        print(json.dumps(doc[name], indent=1)[:1500], flush=True)
        args.json.write_text(json.dumps(doc, indent=1, sort_keys=True) + "\n")
    print(f"-> {args.json}")


if __name__ == "__main__":
    main()
