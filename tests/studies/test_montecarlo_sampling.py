"""Monte Carlo draws and case construction: pure maths, no simulation."""

import numpy as np
import pytest
from scipy.stats import truncnorm

from rh2_sim.params import table2_row
from rh2_sim.studies.joint_case import PHYSICAL, POSITIVE_FLOOR_FRACTION, make_case
from rh2_sim.studies.robustness.sampling import McDistribution, _truncated_normal, draw_sample

STAT_TOL = 2e-3
"""Relative tolerance of moments computed on a fine uniform grid of the inverse CDF."""


def test_sigma_is_a_third_of_the_distance_to_the_nearer_bound():
    d = McDistribution()
    assert d.sigma("R_m") == pytest.approx((4.75 - 4.20) / 3)  # lower bound is nearer
    assert d.sigma("c") == pytest.approx((200.0 - 139.0) / 3)
    assert d.sigma("f_t") == 0.0  # nominal on the paper's upper bound


@pytest.mark.parametrize("lo_sigmas, hi_sigmas", [(3.0, 3.0), (1.0, 5.0), (0.5, 0.5)])
def test_truncated_normal_matches_the_analytic_distribution(lo_sigmas, hi_sigmas):
    mean, sigma = 2.0, 0.3
    lo, hi = mean - lo_sigmas * sigma, mean + hi_sigmas * sigma
    u = (np.arange(20_000) + 0.5) / 20_000
    x = np.array([_truncated_normal(v, mean, sigma, lo, hi) for v in u])
    ref = truncnorm(-lo_sigmas, hi_sigmas, loc=mean, scale=sigma)
    assert x.min() >= lo and x.max() <= hi
    assert x.mean() == pytest.approx(ref.mean(), rel=STAT_TOL)
    assert x.std() == pytest.approx(ref.std(), rel=STAT_TOL)


def test_draws_depend_on_seed_and_index_only():
    d = McDistribution()
    forward = [draw_sample(7, i, d) for i in range(5)]
    backward = [draw_sample(7, i, d) for i in reversed(range(5))][::-1]
    assert forward == backward
    assert draw_sample(8, 0, d) != forward[0]
    assert forward[0] != forward[1]


def test_draws_stay_in_the_domain_and_signals_in_their_ranges():
    d = McDistribution()
    for i in range(200):
        values, seed = draw_sample(0, i, d)
        for s in PHYSICAL:
            lo, hi = d.bounds[s]
            assert lo <= values[s] <= hi, s
        assert 0.5 <= values["f_u"] <= 5.0 and 10.0 <= values["f_d"] <= 20.0
        assert 0.0 <= values["A_d"] <= 25.0 and values["A_u"] > 0.0
        assert 0 <= seed < 2**63


def test_case_rounds_delays_to_the_physics_step_and_floors_positive_parameters():
    c = make_case({"T_ca": 0.00426, "T_sc": 0.00004, "K_b": 0.0, "dC_t": 0.0, "c": 300.0})
    v = c.values()
    assert v["T_ca"] == pytest.approx(0.0043, abs=1e-15)
    assert v["T_sc"] == 0.0
    assert v["K_b"] == pytest.approx(POSITIVE_FLOOR_FRACTION * table2_row("K_b").nominal)
    assert v["dC_t"] == 0.0 and v["c"] == 300.0
    assert c.fixture.actuator.stiffness_nm_per_rad == 300.0
    assert c.bus.actuator_delay_s == v["T_ca"]
    assert v["J_l"] == table2_row("J_l").nominal  # untouched values stay nominal


def test_domain_must_contain_nominal():
    from rh2_sim.errors import ConfigError
    bounds = dict(McDistribution().bounds)
    bounds["c"] = (250.0, 300.0)
    with pytest.raises(ConfigError, match="does not contain its nominal"):
        McDistribution(bounds=bounds)
