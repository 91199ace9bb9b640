"""Stability-domain search: the bracketing/refinement logic on a known domain, and one
real probe (nominal stable, far outside unstable)."""

from concurrent.futures import ThreadPoolExecutor

import pytest

import rh2_sim.studies.domain as domain
from rh2_sim.params import table2_row
from rh2_sim.studies.domain import DomainSearch, search_domains
from rh2_sim.studies.domain_report import domain_table
from rh2_sim.studies.joint_case import make_case

TRUE_FACTORS = {"J_l": (0.3, 5.0), "C_t": (0.0, 40.0), "dC_t": (0.0, 3.0)}
"""Synthetic stable domains (factor of nominal); C_t and ΔC_t may reach 0."""


def _fake_probe(search, controller, points):
    return [TRUE_FACTORS[s][0] <= f <= TRUE_FACTORS[s][1] for s, f in points]


@pytest.fixture
def fake(monkeypatch):
    monkeypatch.setattr(domain, "probe", _fake_probe)


def test_search_finds_known_bounds_to_the_stated_resolution(fake):
    search = DomainSearch(controllers=("pidff",), symbols=("J_l", "C_t", "dC_t"))
    with ThreadPoolExecutor(1) as ex:
        r = search_domains(search, ex)["pidff"]
    res = 2.0 ** (1.0 / (search.points + 1) ** search.rounds)  # octave bracket / 64
    lo, hi = TRUE_FACTORS["J_l"]
    nom = table2_row("J_l").nominal
    assert lo * nom <= r["J_l"]["lower"] <= lo * nom * res
    assert hi * nom / res <= r["J_l"]["upper"] <= hi * nom
    assert r["J_l"]["upper"] < r["J_l"]["upper_unstable"] <= hi * nom * res
    assert r["C_t"]["lower"] == 0.0 and r["C_t"]["lower_capped"]
    assert not r["C_t"]["upper_capped"]
    # ΔC_t < 0: its domain in value order is [3 × nominal, 0]
    assert r["dC_t"]["lower"] == pytest.approx(3.0 * table2_row("dC_t").nominal, rel=res - 1)
    assert r["dC_t"]["upper"] == 0.0


def test_cap_is_reported_when_nothing_is_unstable(monkeypatch):
    monkeypatch.setattr(domain, "probe", lambda s, c, pts: [True] * len(pts))
    search = DomainSearch(controllers=("ipid",), symbols=("c",), max_factor=128.0)
    with ThreadPoolExecutor(1) as ex:
        r = search_domains(search, ex)["ipid"]["c"]
    assert r["upper"] == pytest.approx(128 * 200.0) and r["upper_capped"]
    assert r["lower"] == pytest.approx(200.0 / 128) and r["lower_capped"]
    assert "1.562*, 2.56e+04*" in domain_table({"ipid": {"c": r}}, ["ipid"], ["c"])


def test_real_probe_nominal_stable_and_a_very_soft_joint_unstable():
    base = make_case({"A_u": 0.09})
    search = DomainSearch(base=base, pre_roll_s=0.5, duration_s=1.0)
    # c = 200/64 N·m/rad puts the joint's resonance at 0.5 Hz, far below the 5 Hz reference
    assert domain.probe(search, "pidff", [("c", 1.0), ("c", 1.0 / 64)]) == [True, False]


def test_progress_counts_every_probe_and_ends_at_the_total(monkeypatch):
    """``on_probes(done, total)``: ``done`` grows to the number of probes actually run and
    ``total`` (an upper bound, lowered round by round) ends equal to it."""
    calls, ran = [], []
    search = DomainSearch(controllers=("pidff", "ipid"), symbols=("J_l", "C_t"))

    def counting_probe(s, c, points):
        ran.append(len(points))
        return _fake_probe(s, c, points)

    monkeypatch.setattr(domain, "probe", counting_probe)
    with ThreadPoolExecutor(2) as ex:
        search_domains(search, ex, on_probes=lambda done, total: calls.append((done, total)))
    dones = [d for d, _ in calls]
    assert dones == sorted(dones) and all(d <= t for d, t in calls)
    assert calls[-1] == (sum(ran), sum(ran))
