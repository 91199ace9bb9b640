"""The compiled i-PID tick (rh2_sim.control.native_ipid) is the Python tick, bit for bit.

Each test runs two identical :class:`GroupedController` objects on the same inputs, one
with the compiled tick and one with it removed (``_bind_native = False``: the Python path
only), and compares every command and, at the end, every piece of state (held sample,
last set-point, ∫e, F̂, each FIR ring and its head) bit for bit (``float64`` viewed as
``uint64``: signed zeros and NaN payloads count).
"""

from __future__ import annotations

import numpy as np
import pytest

from rh2_sim.control import (
    AroundReference,
    GroupedController,
    HlpidController,
    Observation,
    Reference,
    make_controller,
    native_ipid,
)
from rh2_sim.walk.gains import load_leg_gains

DT = 0.0024
WALK_IPID = {"alpha": 400.0, "kp": 0.05, "ki": 0.0, "kd": 0.0, "window_s": 0.036,
             "setpoint_rate": "reference"}

# (controller, gains, around the reference?, columns): K_I 0 and > 0, both limits, only
# the absolute one, K_D, the set-point rate FIRs, an input delay, the derivative form of
# F̂, nu = 2, a one-column group
GROUPS = [
    ("ipid", WALK_IPID, True, [0, 1, 6, 7]),
    ("ipid", {"alpha": 300.0, "kp": 0.1, "ki": 2.0, "kd": 0.002, "window_s": 0.012,
              "correction_limit_rad": 0.002, "position_limit_rad": 0.5,
              "setpoint_rate": "setpoint", "input_delay_ticks": 2}, True, [2, 8]),
    ("ipid2", {"position_limit_rad": 0.3}, False, [3, 9, 4]),
    ("ipid", {"estimator": "derivative", "ki": 1.0, "position_limit_rad": 0.05}, False,
     [5, 10]),
    ("ipid", {"ki": 20.0, "correction_limit_rad": 0.01, "window_s": 0.03}, True, [11]),
]


def _grouped(groups, python_only: bool) -> GroupedController:
    ctrls = []
    for name, gains, around, _ in groups:
        c = make_controller(name, dict(gains))
        ctrls.append(AroundReference(c) if around else c)
    g = GroupedController("test", ctrls, [cols for *_, cols in groups])
    g.python_only = python_only
    return g


def _reset(g: GroupedController, shape) -> None:
    g.reset(shape, DT)
    if g.python_only:
        g._bind_native = False


def _inputs(n_sim: int, n_joint: int, ticks: int, seed: int):
    """Realistic ticks: a per-joint reference, a lagged noisy measurement with outliers
    (saturation), about 10 % invalid samples (some NaN), the last joint 0.02 rad off (its
    integrator reaches its clamp)."""
    rng = np.random.default_rng(seed)
    amp = rng.uniform(0.05, 0.5, (n_sim, n_joint))
    freq = rng.uniform(0.5, 3.0, (n_sim, n_joint))
    phase = rng.uniform(0.0, 6.0, (n_sim, n_joint))
    for k in range(ticks):
        t = k * DT

        def ref(s):
            w = 2 * np.pi * freq
            return Reference(amp * np.sin(w * s + phase), amp * w * np.cos(w * s + phase),
                             -amp * w * w * np.sin(w * s + phase))

        measured, actuated = ref(t - 0.002), ref(t + 0.004)
        link = measured.position_rad + rng.normal(0.0, 2e-3, (n_sim, n_joint))
        link[:, -1] += 0.02
        link += np.where(rng.random((n_sim, n_joint)) < 0.05,
                         rng.normal(0.0, 0.3, (n_sim, n_joint)), 0.0)
        valid = rng.random((n_sim, n_joint)) > 0.1
        link = np.where(~valid & (rng.random((n_sim, n_joint)) < 0.3), np.nan, link)
        yield Observation(t, link, valid, measured, actuated)


def _bits(a) -> np.ndarray:
    return np.ascontiguousarray(a, dtype=np.float64).view(np.uint64)


def _state(g: GroupedController) -> list:
    out = []
    for c in g.controllers:
        ipid = c.inner if isinstance(c, AroundReference) else c
        firs = [ipid._f._fir_y, ipid._f._fir_u, ipid._pid._diff._fir]
        if ipid._rate is not None:
            firs += [ipid._rate._vel, ipid._rate._acc]
        out += [ipid._hold._last, ipid._v_prev, ipid._pid.integral, ipid.f_hat]
        out += [f._buf if f._buf is not None else np.zeros(0) for f in firs]
        out += [np.array(float(f._head)) for f in firs]
    return out


def _run_pair(groups, n_sim: int, ticks: int, seed: int, each_tick=None):
    n_joint = sum(len(cols) for *_, cols in groups)
    fast, slow = _grouped(groups, False), _grouped(groups, True)
    for g in (fast, slow):
        _reset(g, (n_sim, n_joint))
    for k, obs in enumerate(_inputs(n_sim, n_joint, ticks, seed)):
        a, b = fast.step(obs), slow.step(obs)
        for x, y in zip((a.position_rad, a.velocity_rad_s, a.acceleration_rad_s2),
                        (b.position_rad, b.velocity_rad_s, b.acceleration_rad_s2),
                        strict=True):
            assert np.shape(x) == (n_sim, n_joint)
            assert np.array_equal(_bits(x), _bits(y)), f"tick {k}"
        if each_tick is not None:
            each_tick(fast)
    return fast, slow


@pytest.mark.parametrize("n_sim", [1, 3])
def test_the_compiled_tick_gives_the_python_commands_and_state_bit_for_bit(n_sim):
    hits = {"correction": 0, "position": 0, "integral": 0}

    def count(g):  # the limits were reached: the saturation and wind-up branches ran
        hits["correction"] += int(np.sum(np.abs(g.controllers[1].inner._v_prev) == 0.002))
        hits["position"] += int(np.sum(np.abs(g.controllers[3]._v_prev) == 0.05))
        hits["integral"] += int(np.sum(np.abs(g.controllers[4].inner._pid.integral)
                                       == 0.01 / 20.0))

    fast, slow = _run_pair(GROUPS, n_sim, ticks=400, seed=n_sim, each_tick=count)
    assert fast._native is not None and slow._native is None  # each ran its own path
    for x, y in zip(_state(fast), _state(slow), strict=True):
        assert np.array_equal(_bits(x), _bits(y))
    assert min(hits.values()) > 0, hits


def test_one_group_the_walk_s_gains_many_rows():
    fast, slow = _run_pair([("ipid", WALK_IPID, True, list(range(12)))], 16, ticks=300,
                           seed=7)
    assert fast._native is not None
    for x, y in zip(_state(fast), _state(slow), strict=True):
        assert np.array_equal(_bits(x), _bits(y))


def test_the_walk_s_controller_runs_the_compiled_tick():
    legs = load_leg_gains("ipid").build([f"{s}_{j}" for s in ("left", "right")
                                         for j in ("hip_yaw", "hip_roll", "hip_pitch", "knee",
                                                   "ankle_pitch", "ankle_roll")])
    legs.reset((1, 12), DT)
    obs = next(_inputs(1, 12, 1, 0))
    legs.step(obs)
    assert isinstance(legs._native, native_ipid.NativeIpid)


def test_rh2_sim_native_0_keeps_the_python_path(monkeypatch):
    monkeypatch.setenv("RH2_SIM_NATIVE", "0")
    native_ipid._load.cache_clear()
    try:
        assert not native_ipid.kernel_available()
        g = _grouped(GROUPS, False)
        _reset(g, (2, 12))
        for obs in _inputs(2, 12, 3, 0):
            g.step(obs)
        assert g._native is None
    finally:
        monkeypatch.undo()
        native_ipid._load.cache_clear()
    assert native_ipid.kernel_available()  # built where this suite runs


def test_a_group_that_is_not_an_ipid_keeps_the_python_path():
    g = GroupedController("mixed", [make_controller("ipid"), HlpidController()],
                          [[0, 1], [2]])
    g.reset((1, 3), DT)
    for obs in _inputs(1, 3, 3, 0):
        g.step(obs)
    assert g._native is None


def test_a_measurement_of_another_shape_hands_back_to_python_with_its_state():
    """The kernel declines a tick it cannot take; the Python path goes on from the same
    state, so the run matches the Python-only run bit for bit."""
    groups = [("ipid", WALK_IPID, True, [0, 1, 2])]
    fast, slow = _grouped(groups, False), _grouped(groups, True)
    for g in (fast, slow):
        _reset(g, (2, 3))
    for k, obs in enumerate(_inputs(2, 3, 60, 3)):
        if k >= 40:  # one row broadcast over both: the Python path accepts it
            obs = Observation(obs.time_s, obs.link_position_rad[:1], obs.valid,
                              obs.ref_measured, obs.ref_actuated)
        a, b = fast.step(obs), slow.step(obs)
        assert np.array_equal(_bits(a.position_rad), _bits(b.position_rad)), f"tick {k}"
        if k == 39:
            assert fast._native is not None
    assert fast._native is None
    for x, y in zip(_state(fast), _state(slow), strict=True):
        assert np.array_equal(_bits(x), _bits(y))


def test_step_into_writes_the_python_command_into_the_closed_loop_s_buffer():
    fast, slow = _grouped(GROUPS, False), _grouped(GROUPS, True)
    for g in (fast, slow):
        _reset(g, (2, 12))
    out = np.full((3, 2, 12), np.nan)
    into = 0
    for k, obs in enumerate(_inputs(2, 12, 100, 5)):
        b = slow.step(obs)
        if fast.step_into(obs, out):
            into += 1
        else:  # the first tick: the Python path, which then binds the compiled one
            assert k == 0
            a = fast.step(obs)
            out[...] = (a.position_rad, a.velocity_rad_s, a.acceleration_rad_s2)
        expected = np.stack((b.position_rad, b.velocity_rad_s, b.acceleration_rad_s2))
        assert np.array_equal(_bits(out), _bits(expected)), f"tick {k}"
    assert into == 99
    assert not fast.step_into(next(_inputs(2, 12, 1, 0)), np.zeros((3, 2, 12), np.float32))
