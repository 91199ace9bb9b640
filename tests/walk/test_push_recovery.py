"""scripts/push_recovery.py's pure parts: the bisection on a synthetic survive(F), the
capture-point bound's formula, the polygon distance, the push windows and the refused
options (no walk is simulated here)."""

from __future__ import annotations

import importlib.util
import math
import sys
from pathlib import Path

import numpy as np
import pytest

SCRIPT = Path(__file__).resolve().parents[2] / "scripts" / "push_recovery.py"


@pytest.fixture(scope="module")
def pr():
    spec = importlib.util.spec_from_file_location("push_recovery", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # its dataclasses look their module up
    spec.loader.exec_module(module)
    yield module
    del sys.modules[spec.name]


@pytest.mark.parametrize("threshold", [0.7, 37.3, 123.4, 399.0])
def test_bisection_brackets_the_threshold(pr, threshold):
    calls = []

    def survives(f):
        calls.append(f)
        return f <= threshold

    res = pr.largest_survived(survives, 400.0, 2.0)
    assert res.survived_n <= threshold < res.fell_n
    assert res.fell_n - res.survived_n <= 2.0
    assert calls[0] == 400.0  # the top first
    assert len(calls) == 1 + math.ceil(math.log2(400.0 / 2.0))
    assert [f for f, _ in res.evaluations] == calls
    assert all(ok == (f <= threshold) for f, ok in res.evaluations)


def test_bisection_reports_an_unbracketed_top(pr):
    res = pr.largest_survived(lambda f: True, 300.0, 2.0)
    assert (res.survived_n, res.fell_n, res.bracketed) == (300.0, None, False)
    assert res.evaluations == ((300.0, True),)


def test_bisection_refuses_a_tolerance_above_the_range(pr):
    with pytest.raises(ValueError, match="tolerance_n"):
        pr.largest_survived(lambda f: True, 2.0, 5.0)


def test_capture_point_bound_formula(pr):
    # a 56 kg LIPM at 0.698 m: ω = √(9.81/0.698) = 3.749 1/s; d = 0.06 m: 12.60 N·s
    assert pr.capture_point_bound_n_s(56.0, 0.698, 0.06) == pytest.approx(12.596, abs=1e-3)
    # the impulse that puts the capture point ξ = c + ċ/ω exactly at the edge
    m, z, d = 40.0, 0.9, 0.08
    j = pr.capture_point_bound_n_s(m, z, d)
    omega = math.sqrt(9.81 / z)
    assert (j / m) / omega == pytest.approx(d)
    assert pr.capture_point_bound_n_s(m, z, 2 * d) == pytest.approx(2 * j)
    with pytest.raises(ValueError, match="com_height_m"):
        pr.capture_point_bound_n_s(m, 0.0, d)


def test_ray_to_polygon_edge(pr):
    square = np.array([[0.0, 0.0], [0.0, 1.0], [2.0, 1.0], [2.0, 0.0]])  # clockwise
    p = np.array([0.5, 0.25])
    assert pr.ray_to_polygon_edge_m(p, np.array([1.0, 0.0]), square) == pytest.approx(1.5)
    assert pr.ray_to_polygon_edge_m(p, np.array([0.0, 1.0]), square) == pytest.approx(0.75)
    assert pr.ray_to_polygon_edge_m(p, np.array([-1.0, 0.0]), square[::-1]) \
        == pytest.approx(0.5)


@pytest.mark.parametrize("argv, word", [
    (["--directions", "+z"], "--directions"),
    (["--phases", "single,single"], "--phases"),
    (["--stabilizer", "maybe"], "--stabilizer"),
    (["--tolerance-n", "nan"], "--tolerance-n"),
    (["--max-force-n", "-5"], "--max-force-n"),
    (["--max-force-n", "1", "--tolerance-n", "2"], "--max-force-n"),
    (["--step", "0"], "--step"),
])
def test_bad_options_refused_in_one_line(pr, capsys, argv, word):
    with pytest.raises(SystemExit) as exc:
        pr.parse_args(argv)
    assert exc.value.code == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and word in err


def test_push_windows_centre_the_push(pr):
    from rh2_sim.planning.gait import Phase

    class Plan:  # the two attributes push_windows reads of a plan, and its gait's phases
        def __init__(self, phases):
            self.gait = type("G", (), {"phases": phases})()
            self.time_s = np.arange(0, 2.0, 0.01)
            self.n_samples = self.time_s.size

    phases = (Phase("pre_roll", 0.0, 0.7, "double_support", None, None, 0),
              Phase("single_support", 0.7, 1.2, "single_support", "right", "left", 0),
              Phase("final_double_support", 1.2, 1.8, "double_support", None, None, 1))
    w = pr.push_windows(Plan(phases), 0.6, None, 0.0002)
    assert w["single"].start_s == pytest.approx(0.6 + 0.95 - 0.05)
    assert w["double"].start_s == pytest.approx(0.6 + 1.5 - 0.05)
    assert w["single"].stance_foot == w["double"].stance_foot == "right"
    from rh2_sim.errors import ConfigError
    with pytest.raises(ConfigError, match="--step 2"):
        pr.push_windows(Plan(phases), 0.6, 2, 0.0002)


def test_monotone_check(pr):
    assert pr.is_monotone([(10.0, True), (20.0, True), (30.0, False), (40.0, False)])
    assert pr.is_monotone([(10.0, True), (20.0, True)])
    assert not pr.is_monotone([(10.0, True), (20.0, False), (30.0, True)])


def test_scan_forces_parsed_sorted_and_refused(pr, capsys):
    assert pr.parse_args(["--scan-n", "50,30,40"]).scan_n == (30.0, 40.0, 50.0)
    with pytest.raises(SystemExit):
        pr.parse_args(["--scan-n", "30,30"])
    assert "--scan-n" in capsys.readouterr().err


def test_criterion_choices(pr, capsys):
    assert pr.parse_args([]).criterion == "detector"
    assert pr.parse_args(["--criterion", "topple"]).criterion == "topple"
    with pytest.raises(SystemExit) as exc:
        pr.parse_args(["--criterion", "wobble"])
    assert exc.value.code == 2 and "--criterion" in capsys.readouterr().err


def test_topple_verdict_needs_the_trunk_recovered(pr):
    limit = pr.RECOVERED_TILT_DEG
    assert pr.verdict(False, "did not fall", limit + 1, 2.6, "topple")[0]
    assert "not recovered" in pr.verdict(False, "", limit + 1, 2.6, "topple")[1]
    assert pr.verdict(False, "did not fall", limit - 1, 2.6, "topple") == (False, "did not fall")
    assert pr.verdict(False, "did not fall", limit + 1, 2.6, "detector") == (False,
                                                                             "did not fall")
    assert pr.verdict(True, "fell", 0.0, 2.6, "topple") == (True, "fell")
