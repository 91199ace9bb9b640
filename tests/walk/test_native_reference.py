"""The plan reference's compiled instant (rh2_sim.walk.native_reference) gives numpy's
numbers bit for bit: θ_d, θ̇_d, θ̈_d at any instant, held before and after the plan."""

from __future__ import annotations

import numpy as np

from rh2_sim.walk import native_reference
from rh2_sim.walk.reference import PlanReference


def _plan(seed: int = 0, n_t: int = 40, n_joint: int = 12):
    rng = np.random.default_rng(seed)
    t = np.arange(n_t) * 0.01
    scale = 10.0 ** rng.integers(-3, 2, (1, n_joint))
    return (t, rng.normal(0.0, 1.0, (n_t, n_joint)) * scale,
            rng.normal(0.0, 5.0, (n_t, n_joint)) * scale,
            rng.normal(0.0, 50.0, (n_t, n_joint)) * scale)


def _bits(ref) -> np.ndarray:
    return np.stack([np.ascontiguousarray(a) for a in
                     (ref.position_rad, ref.velocity_rad_s, ref.acceleration_rad_s2)]
                    ).view(np.uint64)


def test_the_compiled_instant_gives_numpy_s_reference_bit_for_bit():
    fast, slow = PlanReference(*_plan(), time_offset_s=0.3), PlanReference(*_plan(),
                                                                        time_offset_s=0.3)
    assert fast._native is not None  # built where this suite runs
    slow._native = None
    rng = np.random.default_rng(1)
    instants = np.concatenate([rng.uniform(0.0, 1.0, 3000),  # before, inside, after
                               0.3 + np.arange(40) * 0.01, [0.3, 0.69, 0.7, -1.0, 5.0]])
    held = 0
    for t in instants.tolist():
        a, b = fast(t), slow(t)
        assert a.position_rad.shape == (1, 12)
        assert np.array_equal(_bits(a), _bits(b)), t
        held += int(not a.velocity_rad_s.any())
    assert held > 100  # the plan was held before its start and after its end


def test_rh2_sim_native_0_keeps_numpy(monkeypatch):
    monkeypatch.setenv("RH2_SIM_NATIVE", "0")
    native_reference._load.cache_clear()
    try:
        assert PlanReference(*_plan())._native is None
    finally:
        monkeypatch.undo()
        native_reference._load.cache_clear()
    assert PlanReference(*_plan())._native is not None


def test_a_kernel_that_disagrees_with_numpy_is_not_used():
    """The guard that keeps numpy where the BLAS found is not numpy's: a kernel bound to
    another table fails the comparison."""
    table, other = PlanReference(*_plan(0))._table, PlanReference(*_plan(1))._table
    kernel = native_reference.NativeInstant.build(table, np.arange(6))
    assert kernel is not None and kernel.agrees(table)
    assert not kernel.agrees(other)
