"""Runs whose recording would not fit in memory are refused before anything is allocated:
the estimate is the recording's real size, the message says how much and how much there is.
"""

from __future__ import annotations

from dataclasses import fields, replace

import pytest

from rh2_sim.errors import ConfigError
from rh2_sim.memory import available_memory_bytes, check_fits, format_bytes, format_seconds
from rh2_sim.simulation.recording import Recording
from rh2_sim.studies.benchmark import run_benchmark
from rh2_sim.studies.scenario import load_scenario


def test_estimate_is_the_size_of_a_real_recording():
    scenario = load_scenario("feasible")
    result = run_benchmark(scenario, ["pid", "pidff"], duration_s=0.024, pre_roll_s=0.0)
    rec = result.recording
    actual = sum(getattr(rec, f.name).nbytes for f in fields(rec))
    n_tick = rec.time_s.size
    assert n_tick == round(0.024 / scenario.bus.cycle_s)
    assert Recording.bytes_for(n_tick, 2) == actual


def test_too_large_is_refused_with_both_sizes():
    with pytest.raises(ConfigError, match=r"^joint --duration 1e9 s would record 2\.9 TB; "
                                          r"this machine has 23 GB available$"):
        check_fits(f"joint --duration {format_seconds(1e9)} s", 2.9e12,
                   available_bytes=23_000_000_000)
    check_fits("small", 1e6, available_bytes=23_000_000_000)  # fits: no error
    with pytest.raises(ConfigError, match="at least unbounded memory"):
        check_fits("inf", float("inf"), at_least=True, available_bytes=10**9)
    with pytest.raises(ConfigError):
        check_fits("nan", float("nan"), available_bytes=10**9)


def test_units_and_available_memory():
    assert [format_bytes(x) for x in (512, 1.5e3, 2.94e12, 191e12, 23e9)] == [
        "512 B", "1.5 kB", "2.9 TB", "191 TB", "23 GB"]
    assert [format_seconds(x) for x in (1e9, 4.0, 0.25, 1e7)] == ["1e9", "4", "0.25", "1e7"]
    import os

    physical = os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    assert 0 < available_memory_bytes() <= physical


def test_walk_estimate_is_a_lower_bound_of_what_a_walk_fills():
    from rh2_sim.planning import load_scenario as load_step
    from rh2_sim.planning.scenario_loader import resolve_scenario_path
    from rh2_sim.walk import WalkConfig, run_walk
    from rh2_sim.walk.run import walk_recording_bytes

    step = load_step(resolve_scenario_path("acyclic_step"))
    short = replace(step, timing=replace(step.timing, post_roll_s=0.0))
    config = WalkConfig(scenario=short, settle_s=0.0)
    result = run_walk(config)
    joints = sum(getattr(result.joints, f.name).nbytes for f in fields(result.joints))
    bodies = sum(a.nbytes for a in result.bodies.arrays().values())
    bodies += sum(a.nbytes for a in result.sensors.arrays().values())  # IMU, F/T, CoP
    plan = result.plan.configuration.nbytes + 3 * result.plan.q_rad.nbytes
    estimate = walk_recording_bytes(config)
    assert 0.5 * (joints + bodies + plan) <= estimate <= joints + bodies + plan
    # a second controller adds its recordings, not a second plan
    assert 0.5 * (joints + bodies) <= walk_recording_bytes(config, 2) - estimate <= (
        joints + bodies)


def _rss_bytes() -> int:
    with open("/proc/self/status") as f:
        return next(int(x.split()[1]) * 1024 for x in f if x.startswith("VmRSS"))


def test_freed_heap_pages_are_given_back_to_the_system():
    """Blocks freed in the middle of the C heap (the last one kept, so that free() cannot
    shrink the heap from its top) stay resident until release_freed_memory()."""
    import ctypes
    import ctypes.util

    from rh2_sim.memory import release_freed_memory

    libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6")
    libc.malloc.restype, libc.malloc.argtypes = ctypes.c_void_p, [ctypes.c_size_t]
    libc.free.argtypes = [ctypes.c_void_p]
    block, n = 64 * 1024, 400  # below glibc's mmap threshold: from the heap
    blocks = [libc.malloc(block) for _ in range(n)]
    assert all(blocks)
    for b in blocks:
        ctypes.memset(b, 1, block)  # resident
    for b in blocks[:-1]:
        libc.free(b)
    held = _rss_bytes()
    assert release_freed_memory() is True  # glibc (Linux)
    released = held - _rss_bytes()
    libc.free(blocks[-1])
    assert released >= 0.5 * block * (n - 1), released
