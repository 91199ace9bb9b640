"""The compiled stabilizer update (rh2_sim.balance.native_update) is the Python update, bit
for bit, and ``RH2_SIM_NATIVE=0`` turns it off."""

from __future__ import annotations

import ctypes
from dataclasses import fields, replace

import numpy as np
import pytest

from rh2_sim.balance import native_update
from rh2_sim.balance.stabilizer import Stabilizer
from rh2_sim.params.sensors import SensorNoise
from rh2_sim.planning.scenario import FaultsSpec
from rh2_sim.walk import WalkConfig, run_walk

STEP = "gaits/acyclic_step.toml"


def _walk(scenario, plan, stop_s: float, native: bool, monkeypatch):
    """(every recorded array by name, the stabilizer, how many ticks the kernel handed the
    landing consistency's mismatch to Python) of one stabilized walk."""
    with monkeypatch.context() as mp:
        mp.setenv("RH2_SIM_NATIVE", "1" if native else "0")
        native_update._load.cache_clear()
        seen, handed = [], [0]
        start, update = Stabilizer.start, native_update.NativeUpdate.update

        def started(self, n_tick, stepper):
            start(self, n_tick, stepper)
            seen.append(self)

        def counted(self, k, stepper):
            finish = self._finish

            def finishing(*args):
                handed[0] += 1
                return finish(*args)

            self._finish = finishing
            try:
                update(self, k, stepper)
            finally:
                self._finish = finish

        mp.setattr(Stabilizer, "start", started)
        mp.setattr(native_update.NativeUpdate, "update", counted)
        try:
            r = run_walk(WalkConfig(scenario=scenario, stabilizer=True), plan, stop_s=stop_s)
        finally:
            native_update._load.cache_clear()
    arrays = {f"joints.{f.name}": getattr(r.joints, f.name) for f in fields(r.joints)}
    arrays.update({f"sensors.{k}": v for k, v in r.sensors.arrays().items()})
    arrays.update({f"stabilizer.{f.name}": getattr(r.stabilizer, f.name)
                   for f in fields(r.stabilizer)})
    arrays["final.qpos"] = r.legs.plant.data.qpos.copy()
    (stabilizer,) = seen
    return arrays, stabilizer, handed[0]


def _assert_same_bits(a: dict, b: dict) -> None:
    assert a.keys() == b.keys()
    for name in a:
        x, y = np.asarray(a[name]), np.asarray(b[name])
        assert x.shape == y.shape and x.dtype == y.dtype, name
        if x.dtype == np.float64:  # the bits, NaN and the sign of zero included
            x, y = x.view(np.int64), y.view(np.int64)
        np.testing.assert_array_equal(x, y, err_msg=name)


VARIANTS = {
    # the heading feedback on a straight step: its swing corrections and, after the
    # first landing (plan 1.2 s), the landing consistency's mismatch (numpy's BLAS)
    "heading": ({"heading_feedback": "always"}, {}, 0.6 + 1.45),
    # bus faults on the sensor frames: the recorder reads them in Python (jitter, held
    # frames), the kernel the rest
    "sensor faults": ({}, {"faults": FaultsSpec(sensor_frame_loss=0.2,
                                                sensor_jitter_s=0.0004)}, 1.2),
    # no sensor noise: no draws
    "no noise": ({}, {"sensors": SensorNoise(0.0, 0.0, 0.0, 0.0, 0.0)}, 1.2),
}


@pytest.mark.parametrize("variant", VARIANTS)
def test_compiled_update_is_the_python_update_bit_for_bit(variant, shipped_plan, monkeypatch):
    stabilizer_changes, scenario_changes, stop_s = VARIANTS[variant]
    scenario, plan = shipped_plan(STEP)  # the plan does not depend on what changes here
    scenario = replace(scenario, stabilizer=replace(scenario.stabilizer, enabled=True,
                                                    **stabilizer_changes),
                       **scenario_changes)
    compiled, stab_c, handed = _walk(scenario, plan, stop_s, True, monkeypatch)
    python, stab_py, _ = _walk(scenario, plan, stop_s, False, monkeypatch)
    assert stab_c._native is not None and stab_py._native is None
    _assert_same_bits(compiled, python)
    # the state left in the law and the heading feedback is the Python update's too
    np.testing.assert_array_equal(stab_c.law._flat, stab_py.law._flat)
    assert stab_c.law._started and stab_py.law._started
    offsets = compiled["stabilizer.joint_offset_rad"]
    assert np.abs(offsets).max() > 0  # the stabilizer corrected: the test can fail
    if variant == "heading":
        h_c, h_py = stab_c.heading, stab_py.heading
        assert h_c.error_rad == h_py.error_rad
        assert (h_c._swing, h_c._landed) == (h_py._swing, h_py._landed) == ([0, -1],
                                                                            [True, True])
        np.testing.assert_array_equal(h_c.correction, h_py.correction)
        assert np.abs(h_c.correction).max() > 0
        assert handed > 10  # the landing consistency ran (≈ 0.15 s after the landing)
    if variant == "sensor faults":  # lost sensor frames and encoder samples (held)
        assert not compiled["sensors.sensor_frame_valid"].all()
        assert not compiled["joints.sample_valid"].all()


def test_rh2_sim_native_0_turns_the_compiled_update_off(monkeypatch):
    monkeypatch.setenv("RH2_SIM_NATIVE", "0")
    assert native_update._load.__wrapped__() is None
    monkeypatch.setenv("RH2_SIM_NATIVE", "1")
    assert native_update._load.__wrapped__() is not None


def _doubles(address: int, n: int) -> np.ndarray:
    return np.ctypeslib.as_array((ctypes.c_double * n).from_address(address))


def test_the_contractions_check_rejects_another_summation_order():
    """:func:`native_update._contractions_match` holds for the kernel here, and fails for
    contractions summed in another order (then the Python update is kept)."""
    lib = native_update.kernel()
    assert native_update._contractions_match(lib, 12)

    class PlainOrder:  # the kernel's, but ``fij,j->fi`` summed left to right
        @staticmethod
        def rh2_stab_contractions(n_joint, J, v, *rest):
            lib.rh2_stab_contractions(n_joint, J, v, *rest)
            rows, vector = _doubles(J, 6 * n_joint).reshape(6, n_joint), _doubles(v, n_joint)
            out = _doubles(rest[-1], 6)
            for i, row in enumerate(rows.tolist()):
                acc = 0.0
                for a, b in zip(row, vector.tolist(), strict=True):
                    acc += a * b
                out[i] = acc

    assert not native_update._contractions_match(PlainOrder, 12)


def test_the_corrected_reference_answers_float_instants_as_the_plan_does(shipped_plan):
    """The stabilized walk's reference (plan + offset) declares ``scalar_instant`` like
    the plan's, so the closed loop asks it at float instants (before: arrays of instants,
    the slower path, for the same numbers)."""
    from rh2_sim.balance.stabilizer import CorrectedReference
    from rh2_sim.simulation.stepper import _scalar_instants
    from rh2_sim.walk.reference import PlanReference

    _, plan = shipped_plan(STEP)
    n_j = plan.q_rad.shape[1]
    base = PlanReference(plan.time_s, plan.q_rad, plan.qd_rad_per_s, plan.qdd_rad_per_s2,
                         time_offset_s=0.6)
    ref = CorrectedReference(base, (1, n_j))
    rng = np.random.default_rng(3)
    ref.offset_rad[:], ref.offset_rate_rad_s[:] = rng.normal(0, 0.01, (2, 1, n_j))
    delays = np.full((1, n_j), 0.002)
    assert _scalar_instants(ref, (1, n_j), delays, delays)
    for t_s in (0.0, 0.61234567, 1.3, 2.0 - 0.002, 10.0):
        at_float, at_array = ref(t_s), ref(np.full((1, n_j), t_s))
        for name in ("position_rad", "velocity_rad_s", "acceleration_rad_s2"):
            a, b = getattr(at_float, name), getattr(at_array, name)
            assert a.shape == b.shape == (1, n_j)
            np.testing.assert_array_equal(a.view(np.int64), b.view(np.int64))
    assert np.ptp(ref(1.3).velocity_rad_s) > 0  # a moving instant: the test can fail


def test_the_soles_trigonometry_table_is_the_laws_own_call_per_sample():
    """The kernel's table of the soles' ``np.cos``/``np.sin`` holds, for every sample, what
    the law computes for its pair (``np.cos(np.array(pair))``), the sign of zero included
    (−0.0 and 0.0 are distinct pairs: their sines differ)."""
    yaw = np.array([[0.0, -0.0], [-0.0, 0.0], [0.3, 0.1], [0.0, -0.0], [0.3, 0.1],
                    [-1e-300, 2.5]])
    cos, sin = native_update._sole_trig(yaw)
    for row, c, s in zip(yaw, cos, sin, strict=True):
        pair = np.array(row.tolist())
        np.testing.assert_array_equal(c.view(np.int64), np.cos(pair).view(np.int64))
        np.testing.assert_array_equal(s.view(np.int64), np.sin(pair).view(np.int64))


def test_the_step_adjustment_keeps_the_python_update():
    """The compiled update has no step adjustment: with it, bind refuses (the Python update
    runs, whose numbers include it)."""
    from types import SimpleNamespace

    stabilizer = SimpleNamespace(step_adjustment=object(), posture=None)
    assert native_update.bind(stabilizer, 10, None) is None


SOLE_TILT = {"sole_roll_gain": 0.5, "sole_pitch_gain": 0.3,
             "sole_roll_feedforward_gain": 0.4, "sole_pitch_feedforward_gain": 0.2}


def test_the_sole_tilt_compensation_is_compiled_bit_for_bit(shipped_plan, monkeypatch):
    """The sole tilt compensation (feedback and feedforward, both axes) in the compiled
    update: the step's walk into its single support (plan 0.7–1.0 s of 0.7–1.2 s) gives
    the Python update's recordings bit for bit, and the compensation's state left at the
    end is the Python one's (before: bind refused a stabilizer with it)."""
    scenario, plan = shipped_plan(STEP)
    scenario = replace(scenario, stabilizer=replace(scenario.stabilizer, enabled=True,
                                                    **SOLE_TILT))
    stop_s = 1.6
    compiled, stab_c, _ = _walk(scenario, plan, stop_s, True, monkeypatch)
    python, stab_py, _ = _walk(scenario, plan, stop_s, False, monkeypatch)
    assert stab_c.posture is not None and stab_c._native is not None
    assert stab_py._native is None
    _assert_same_bits(compiled, python)
    p_c, p_py = stab_c.posture, stab_py.posture
    for name in ("offset_rad", "rate_rad_s", "tilt_rad"):
        np.testing.assert_array_equal(getattr(p_c, name).view(np.int64),
                                      getattr(p_py, name).view(np.int64), err_msg=name)
    assert np.abs(p_c.offset_rad).max() > 1e-5  # the compensation ran: the test can fail
    # its sole offsets are recorded, the last tick's being the state left
    np.testing.assert_array_equal(compiled["stabilizer.sole_tilt_offset_rad"][-1], p_c.offset_rad)
    # its offsets are in the joints' reference: without it the recordings differ
    off = replace(scenario, stabilizer=replace(scenario.stabilizer, **dict.fromkeys(
        SOLE_TILT, 0.0)))
    plain, stab_plain, _ = _walk(off, plan, stop_s, True, monkeypatch)
    assert stab_plain.posture is None
    assert not plain["stabilizer.sole_tilt_offset_rad"].any()
    assert not np.array_equal(plain["stabilizer.joint_offset_rad"],
                              compiled["stabilizer.joint_offset_rad"])
