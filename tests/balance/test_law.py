"""The stabilizer's control law on synthetic inputs: signs and analytic magnitudes."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rh2_sim.balance.law import StabilizerLaw, desired_zmp_shift_m
from rh2_sim.params.stabilizer import StabilizerParams

OMEGA = math.sqrt(9.81 / 0.7)
DT = 0.0024


def _law(**gains) -> StabilizerLaw:
    return StabilizerLaw(StabilizerParams(**gains), OMEGA, DT, n=1)


def test_a_dcm_error_shifts_the_desired_zmp_the_same_way_by_one_plus_k_over_omega():
    for k in (0.0, 1.0, 3.0):
        shift = desired_zmp_shift_m(np.array([[0.01, -0.004]]), OMEGA, k)
        np.testing.assert_allclose(shift, (1 + k / OMEGA) * np.array([[0.01, -0.004]]))
    law = _law(dcm_gain_per_s=2.0)
    for _ in range(3):  # a constant CoM error: rate 0, DCM error = CoM error
        law.step(np.array([[0.01, -0.004]]), np.zeros((1, 2)), np.zeros((1, 2)),
                 np.zeros((1, 2)))
    np.testing.assert_allclose(law.dcm_error_m, [[0.01, -0.004]], atol=1e-12)
    np.testing.assert_allclose(law.zmp_shift_m, (1 + 2.0 / OMEGA) * np.array([[0.01, -0.004]]))


def test_the_desired_zmp_makes_the_lipm_dcm_error_decay_at_the_gain():
    """ξ̇ = ω(ξ − p) with p = p_ref + Δp_d: the error obeys ė_ξ = −k e_ξ."""
    k, e = 2.0, 0.01
    de = OMEGA * (e - desired_zmp_shift_m(e, OMEGA, k))
    assert de == pytest.approx(-k * e)


def test_the_zmp_shift_is_clipped():
    law = _law(max_zmp_shift_m=0.02)
    law.step(np.array([[0.5, -0.5]]), np.zeros((1, 2)), np.zeros((1, 2)), np.zeros((1, 2)))
    np.testing.assert_allclose(law.zmp_shift_m, [[0.02, -0.02]])


def test_com_correction_follows_the_zmp_error_and_opposes_the_com_error():
    """Δċ = k_p (Δp_meas − Δp_d) − k_c ê_c (− leak): one tick from rest."""
    law = _law(zmp_gain_per_s=0.5, com_gain_per_s=0.0, dcm_gain_per_s=0.0)
    law.step(np.zeros((1, 2)), np.array([[0.02, -0.01]]), np.full((1, 2), 300.0),
             np.zeros((1, 2)))
    a = law.alpha  # the measured ZMP error goes through the filter
    np.testing.assert_allclose(law.com_offset_rate_m_s, 0.5 * a * np.array([[0.02, -0.01]]))
    law = _law(zmp_gain_per_s=0.0, com_gain_per_s=1.0, dcm_gain_per_s=0.0)
    law.step(np.array([[0.01, 0.0]]), np.full((1, 2), np.nan), np.zeros((1, 2)),
             np.zeros((1, 2)))
    np.testing.assert_allclose(law.com_offset_rate_m_s, [[-0.01, 0.0]])


def test_ankle_admittance_moves_the_cop_toward_the_desired_one():
    """The measured ZMP behind the desired: pitch the loaded sole toes-down (+pitch), at
    A·F_z·error; a ZMP to the right of the desired: roll left side down (−roll); an
    unloaded foot does nothing."""
    law = _law(ankle_admittance_rad_per_n_m_s=0.01, dcm_gain_per_s=0.0, zmp_gain_per_s=0.0,
               com_gain_per_s=0.0, velocity_cutoff_hz=100.0)
    law.step(np.zeros((1, 2)), np.array([[-0.01, -0.02]]), np.array([[400.0, 0.0]]),
             np.zeros((1, 2)))
    a = law.alpha
    roll, pitch = law.ankle_rate_rad_s[0, 0]
    assert pitch == pytest.approx(0.01 * 400 * 0.01 * a)
    assert roll == pytest.approx(-0.01 * 400 * 0.02 * a)
    np.testing.assert_array_equal(law.ankle_rate_rad_s[0, 1], 0.0)


def test_ankle_admittance_works_in_the_sole_frame():
    """A sole turned by 90°: a world-x CoP error is its −y (roll), not its pitch."""
    law = _law(ankle_admittance_rad_per_n_m_s=0.01, dcm_gain_per_s=0.0, zmp_gain_per_s=0.0,
               com_gain_per_s=0.0)
    law.step(np.zeros((1, 2)), np.array([[-0.01, 0.0]]), np.array([[400.0, 400.0]]),
             np.array([[math.pi / 2, 0.0]]))
    roll, pitch = law.ankle_rate_rad_s[0, 0]
    assert abs(pitch) < 1e-12 and roll > 0  # desired − measured = +x world = −y of the sole
    assert law.ankle_rate_rad_s[0, 1, 1] > 0


def test_the_law_is_batched():
    law = StabilizerLaw(StabilizerParams(), OMEGA, DT, n=3)
    e = np.array([[0.01, 0.0], [0.0, 0.0], [-0.01, 0.0]])
    law.step(e, np.zeros((3, 2)), np.full((3, 2), 300.0), np.zeros((3, 2)))
    assert law.zmp_shift_m[0, 0] > 0 and law.zmp_shift_m[1, 0] == 0 and law.zmp_shift_m[2, 0] < 0
    np.testing.assert_allclose(law.com_offset_m[0], -law.com_offset_m[2])


def test_the_dcm_integral_adds_k_i_times_the_leaky_integral_to_the_desired_zmp():
    """A constant DCM error e (CoM error, no rate): İ = e − I/T_leak from 0, so after N
    ticks I = e·T(1 − (1 − dt/T)^N) and Δp_d = (1 + k_ξ/ω) e + k_i I (Caron's DCM-PI)."""
    ki, kx, leak, e = 2.0, 1.0, 1.0, np.array([[0.004, -0.002]])
    law = _law(dcm_integral_gain_per_s=ki, dcm_gain_per_s=kx, leak_time_s=leak)
    n = 200
    for _ in range(n):
        law.step(e, np.full((1, 2), np.nan), np.zeros((1, 2)), np.zeros((1, 2)))
    integral = e * leak * (1.0 - (1.0 - DT / leak) ** n)
    np.testing.assert_allclose(law.dcm_integral_m_s, integral, rtol=1e-9)
    np.testing.assert_allclose(law.zmp_shift_m, (1 + kx / OMEGA) * e + ki * integral,
                               rtol=1e-9)
    # a bias the proportional term leaves: the integral keeps moving the ZMP toward it
    assert np.all(np.abs(law.zmp_shift_m) > np.abs(desired_zmp_shift_m(e, OMEGA, kx)))


def test_the_dcm_integral_is_bounded_by_the_zmp_limit_and_off_by_default():
    law = _law(dcm_integral_gain_per_s=5.0, max_zmp_shift_m=0.01, dcm_gain_per_s=0.0)
    for _ in range(2000):
        law.step(np.array([[0.009, 0.0]]), np.full((1, 2), np.nan), np.zeros((1, 2)),
                 np.zeros((1, 2)))
    assert 5.0 * law.dcm_integral_m_s[0, 0] == pytest.approx(0.01)  # held at the limit
    assert law.zmp_shift_m[0, 0] == pytest.approx(0.01)
    off = _law()  # default k_i = 0: the integral never runs, Δp_d is the proportional one
    off.step(np.array([[0.01, 0.0]]), np.full((1, 2), np.nan), np.zeros((1, 2)),
             np.zeros((1, 2)))
    np.testing.assert_array_equal(off.dcm_integral_m_s, 0.0)
    np.testing.assert_array_equal(off.zmp_shift_m, desired_zmp_shift_m(off.dcm_error_m,
                                                                       OMEGA, 1.0))


def test_the_dcm_integral_waits_for_the_corrections():
    """Before the plan starts (``correct=False``) the integral does not wind up."""
    law = _law(dcm_integral_gain_per_s=2.0)
    for _ in range(50):
        law.step(np.array([[0.01, 0.01]]), np.full((1, 2), np.nan), np.zeros((1, 2)),
                 np.zeros((1, 2)), correct=False)
    np.testing.assert_array_equal(law.dcm_integral_m_s, 0.0)


def _ffd(law, fz, zmp, both=True):
    """One foot force tick with the soles at y = ±0.1 m and the plan's ZMP ``zmp``."""
    law.foot_force_step(np.array([fz], dtype=float),
                        np.array([[[0.0, 0.1], [0.0, -0.1]]]), np.array([zmp], dtype=float),
                        np.array([both]))


def test_foot_force_difference_raises_the_foot_that_carries_more_than_its_share():
    """Δż = K_f((F_L − F_R) − (2α − 1)(F_L + F_R)), α from the desired ZMP between the
    soles (Kajita 2010): ZMP midway (α = ½), 400 N left / 200 N right: Δż = +200 K_f
    (raise the left); ZMP on the left sole (α = 1): −400 K_f (lower it)."""
    k = 1e-4
    law = _law(foot_force_gain_m_per_n_s=k)  # zmp_shift 0: the desired ZMP is the plan's
    _ffd(law, [400.0, 200.0], [0.0, 0.0])
    assert law.foot_height_difference_rate_m_s[0] == pytest.approx(200 * k)
    assert law.foot_height_difference_m[0] == pytest.approx(200 * k * DT)
    law = _law(foot_force_gain_m_per_n_s=k)
    _ffd(law, [400.0, 200.0], [0.0, 0.1])
    assert law.foot_height_difference_rate_m_s[0] == pytest.approx(-400 * k)
    law = _law(foot_force_gain_m_per_n_s=k)
    _ffd(law, [400.0, 200.0], [0.0, 0.05])  # α = ¾: ΔF_d = 300 N, error −100 N
    assert law.foot_height_difference_rate_m_s[0] == pytest.approx(-100 * k)


def test_foot_force_difference_acts_in_double_support_or_an_early_landing_only():
    k, leak = 1e-4, 0.5
    law = _law(foot_force_gain_m_per_n_s=k, leak_time_s=leak)
    law.foot_height_difference_m[:] = 0.004
    _ffd(law, [600.0, 0.0], [0.0, 0.1], both=False)  # single support: only the leak
    assert law.foot_height_difference_rate_m_s[0] == pytest.approx(-0.004 / leak)
    law.foot_height_difference_m[:] = 0.0
    _ffd(law, [500.0, 40.0], [0.0, 0.1], both=False)  # the swing foot already loaded
    assert law.foot_height_difference_rate_m_s[0] == pytest.approx(-80 * k)
    law.foot_height_difference_m[:] = 0.0
    _ffd(law, [0.0, 20.0], [0.0, -0.1], both=True)  # nothing loaded: nothing to do
    assert law.foot_height_difference_rate_m_s[0] == 0.0


def test_foot_force_difference_is_clipped_and_off_at_zero_gain():
    law = _law(foot_force_gain_m_per_n_s=0.01, max_foot_height_difference_m=0.003)
    for _ in range(20):
        _ffd(law, [600.0, 0.0], [0.0, 0.0])
    assert law.foot_height_difference_m[0] == pytest.approx(0.003)
    off = _law(foot_force_gain_m_per_n_s=0.0)
    _ffd(off, [600.0, 0.0], [0.0, 0.0])
    assert off.foot_height_difference_m[0] == 0.0


def _random_ticks(rng, n_tick):
    """Inputs of ``n_tick`` law ticks covering every branch: unmeasured ZMP, NaN/inf/negative
    forces, unloaded/loaded feet, clipped corrections, changing sole yaw, correct off/on."""
    for k in range(n_tick):
        zmp = rng.normal(0.0, 0.03, 2)
        if rng.random() < 0.2:
            zmp[rng.integers(2)] = np.nan
        fz = rng.choice([0.0, 10.0, 29.999, 30.0, 250.0, 600.0], 2) + rng.normal(0, 5, 2)
        if rng.random() < 0.1:
            fz[rng.integers(2)] = rng.choice([np.nan, np.inf, -np.inf, -3.0])
        yaw = rng.choice([0.0, 0.3, -1.2], 2) + (rng.normal(0, 0.1, 2) if k % 7 else 0.0)
        soles = np.array([[0.0, 0.1], [0.0, -0.1]]) + rng.normal(0, 0.05, (2, 2))
        if k % 23 == 0:
            soles[1] = soles[0]  # coincident soles: |p_L − p_R|² floored
        yield (rng.normal(0.0, 0.02, 2), zmp, fz, yaw, k > 20, soles,
               rng.normal(0.0, 0.05, 2), bool(rng.random() < 0.5))


@pytest.mark.parametrize("gains", [
    {}, {"dcm_integral_gain_per_s": 3.0, "foot_force_gain_m_per_n_s": 2e-4},
    {"dcm_integral_gain_per_s": 40.0, "max_zmp_shift_m": 0.005, "max_com_offset_m": 0.002,
     "max_ankle_offset_rad": 0.001, "foot_force_gain_m_per_n_s": 5e-3,
     "max_foot_height_difference_m": 0.001, "zmp_gain_per_s": 5.0, "com_gain_per_s": 3.0,
     "ankle_admittance_rad_per_n_m_s": 0.05}])
def test_one_walks_float_path_is_the_array_path_bit_for_bit(gains):
    """n = 1 runs the law on Python floats; the same inputs in every row of an n = 2 law
    (the array path) give exactly the same state after every tick."""
    params, rng = StabilizerParams(**gains), np.random.default_rng(13)
    one, two = StabilizerLaw(params, OMEGA, DT, n=1), StabilizerLaw(params, OMEGA, DT, n=2)
    names = ("com_error_m", "com_rate_m_s", "dcm_error_m", "zmp_shift_m", "dcm_integral_m_s",
             "com_offset_m", "com_offset_rate_m_s", "ankle_offset_rad", "ankle_rate_rad_s",
             "zmp_error_m", "foot_height_difference_m", "foot_height_difference_rate_m_s")
    clipped = False
    for com, zmp, fz, yaw, correct, soles, plan_zmp, both in _random_ticks(rng, 400):
        one.step(com[None], zmp[None], fz[None], yaw[None], correct=correct)
        two.step(np.stack([com] * 2), np.stack([zmp] * 2), np.stack([fz] * 2),
                 np.stack([yaw] * 2), correct=correct)
        if correct:  # (an infinite force would overflow F_L + F_R: NaN in both paths)
            fz = np.where(np.isinf(fz), 700.0, fz)
            one.foot_force_step(fz[None], soles[None], plan_zmp[None], np.array([both]))
            two.foot_force_step(np.stack([fz] * 2), np.stack([soles] * 2),
                                np.stack([plan_zmp] * 2), np.array([both] * 2))
        for name in names:
            a, b = getattr(one, name), getattr(two, name)
            assert a.shape == b.shape[1:] or a.shape[1:] == b.shape[1:]
            np.testing.assert_array_equal(a[0], b[0], err_msg=name)
            np.testing.assert_array_equal(b[0], b[1], err_msg=name)
        clipped |= abs(one.com_offset_m[0, 0]) == params.max_com_offset_m
    assert np.all(np.isfinite(one.ankle_offset_rad)) and np.any(one.ankle_offset_rad != 0)
    assert np.isfinite(one.foot_height_difference_m[0])
    assert (one.foot_height_difference_m[0] != 0) == (params.foot_force_gain_m_per_n_s > 0)
    if gains.get("max_com_offset_m"):
        assert clipped  # the limits were reached
