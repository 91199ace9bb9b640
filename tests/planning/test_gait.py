"""The gait representation and the contact schedule, generic over a footstep list.

A three-step walk (left, right, left) from soles 0.2 m apart: phases contiguous, support
polygons the hull of the soles on the ground, each swing from the foot's previous foothold
to its next one, the nominal ZMP inside the polygon of its phase.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from rh2_sim.errors import ConfigError, ParameterError
from rh2_sim.planning import (
    ContactSchedule,
    Footstep,
    Gait,
    Phase,
    SupportPolygon,
    gait_from_footsteps,
    load_scenario,
    step_gait,
)
from rh2_sim.planning.support import sole_corners

LENGTH_M, WIDTH_M = 0.22, 0.12
SOLES = {"left": np.array([0.0, 0.1, 0.0]), "right": np.array([0.0, -0.1, 0.0])}
STEPS = (Footstep("left", (0.15, 0.1, 0.0), 0.7, 0.5, 0.04),
         Footstep("right", (0.30, -0.1, 0.0), 1.4, 0.5, 0.03),
         Footstep("left", (0.30, 0.1, 0.0), 2.1, 0.5, 0.05))
SHIFT_S, STAND_S, STOP_S = 0.3, 3.2, 3.5


@pytest.fixture(scope="module")
def walk():
    gait = gait_from_footsteps(SOLES, STEPS, SHIFT_S, STAND_S, STOP_S)
    return gait, ContactSchedule(gait, LENGTH_M, WIDTH_M)


def _landed(foot: str, t: float) -> np.ndarray:
    """Where ``foot`` rests at ``t`` by hand: its last footstep landed, else its start."""
    done = [s.position_m for s in STEPS if s.foot == foot and s.touchdown_s <= t]
    return np.array(done[-1]) if done else SOLES[foot]


def test_phases_are_contiguous_and_alternate(walk):
    gait, _ = walk
    ph = gait.phases
    assert ph[0].start_s == 0.0 and ph[-1].stop_s == STOP_S
    assert all(a.stop_s == b.start_s for a, b in zip(ph, ph[1:], strict=False))
    assert [p.kind[0] for p in ph] == list("ddsdsdsdd")  # pre-roll, shift, 3 steps, final, post
    assert gait.phase_names == ("pre_roll", "double_support", "single_support",
                                "double_support_1", "single_support_1", "double_support_2",
                                "single_support_2", "final_double_support", "post_roll")
    singles = [p for p in ph if p.kind == "single_support"]
    for k, (p, s) in enumerate(zip(singles, STEPS, strict=True)):
        assert (p.start_s, p.stop_s, p.swing_foot, p.step_index) == (
            s.lift_off_s, s.touchdown_s, s.foot, k)
        assert p.stance_foot != p.swing_foot
    t = np.linspace(0.0, STOP_S, 3501)
    idx = gait.phase_index(t)
    assert np.all(np.diff(idx) >= 0) and idx[0] == 0 and idx[-1] == len(ph) - 1
    for k, p in enumerate(ph):
        inside = t[idx == k]
        assert inside.min() >= p.start_s - 1e-9 and inside.max() <= p.stop_s + 1e-9
    assert gait.maneuver_s == (SHIFT_S, STEPS[-1].touchdown_s)


def test_polygons_are_the_hull_of_the_soles_on_the_ground(walk):
    gait, schedule = walk
    for p, poly in zip(gait.phases, schedule.polygons(), strict=True):
        feet = ("left", "right") if p.kind == "double_support" else (p.stance_foot,)
        corners = np.vstack([sole_corners(_landed(f, p.start_s), LENGTH_M, WIDTH_M)
                             for f in feet])
        assert poly.margin_m(corners).min() >= -1e-12  # every sole corner inside or on it
        hull_vertex_is_a_corner = [np.min(np.linalg.norm(corners - v, axis=1)) < 1e-12
                                   for v in poly.vertices]
        assert all(hull_vertex_is_a_corner)
    single = schedule.polygons()[4]  # step 1: the right foot swings, the left one carries
    assert single.vertices.shape == (4, 2)
    np.testing.assert_allclose(single.centroid, STEPS[0].position_m[:2], atol=1e-12)


def test_each_swing_goes_from_the_previous_to_the_next_foothold(walk):
    _, schedule = walk
    for s in STEPS:
        t = np.array([s.lift_off_s, s.lift_off_s + 0.5 * s.swing_duration_s, s.touchdown_s])
        states = schedule.sole_states(t)
        pos, vel, _ = states[s.foot]
        np.testing.assert_allclose(pos[0], _landed(s.foot, s.lift_off_s), atol=1e-15)
        np.testing.assert_allclose(pos[2], s.position_m, atol=1e-15)
        assert pos[1, 2] == pytest.approx(s.lift_height_m, abs=1e-15)  # apex at mid-swing
        np.testing.assert_allclose(vel[[0, 2]], 0.0, atol=1e-15)
        other = "right" if s.foot == "left" else "left"
        opos, ovel, _ = states[other]
        np.testing.assert_allclose(opos, np.tile(_landed(other, s.lift_off_s), (3, 1)),
                                   atol=1e-15)
        assert not ovel.any()
    # between two steps of the same foot it rests where the first one put it
    t = np.linspace(STEPS[0].touchdown_s, STEPS[2].lift_off_s, 50)
    np.testing.assert_allclose(schedule.sole_states(t)["left"][0],
                               np.tile(STEPS[0].position_m, (50, 1)), atol=1e-15)


def test_zmp_reference_stays_inside_the_support_and_is_continuous(walk):
    gait, schedule = walk
    t = np.linspace(0.0, STOP_S, 7001)
    zmp = schedule.zmp_reference_m(t)
    polygons = schedule.polygons()
    margin = np.array([polygons[k].margin_m(z) for k, z in zip(gait.phase_index(t), zmp,
                                                                 strict=True)])
    assert margin.min() > 0.05  # at least most of half a sole width inside
    assert np.abs(np.diff(zmp, axis=0)).max() < 1e-3  # no jump (≤ 0.3 m per 0.2 s)
    for p in gait.phases:
        mid = np.array([0.5 * (p.start_s + p.stop_s)])
        if p.kind == "single_support":  # over the stance sole
            np.testing.assert_allclose(schedule.zmp_reference_m(mid)[0],
                                       _landed(p.stance_foot, p.start_s)[:2], atol=1e-15)
    ends = schedule.zmp_reference_m(np.array([0.0, STOP_S]))
    np.testing.assert_allclose(ends[0], [0.0, 0.0], atol=1e-15)  # between the soles
    np.testing.assert_allclose(ends[1], [0.30, 0.0], atol=1e-15)


def test_turned_foothold_turns_its_sole_in_the_polygon():
    steps = (Footstep("left", (0.1, 0.1, 0.0), 0.7, 0.5, 0.04, yaw_rad=np.pi / 2),)
    gait = gait_from_footsteps(SOLES, steps, SHIFT_S, 1.8, 2.1)
    final = ContactSchedule(gait, LENGTH_M, WIDTH_M).polygons()[-1]
    # the left sole now lies across: its length along y, its width along x
    xs, ys = final.vertices[:, 0], final.vertices[:, 1]
    assert xs.max() == pytest.approx(0.1 + WIDTH_M / 2, abs=1e-12)
    assert ys.max() == pytest.approx(0.1 + LENGTH_M / 2, abs=1e-12)


def test_the_scenario_step_is_one_footstep_and_five_phases():
    scenario = load_scenario("gaits/acyclic_step.toml")
    gait = step_gait(scenario, SOLES)
    timing, step = scenario.timing, scenario.step
    assert gait.phase_names == timing.phase_names
    assert [p.start_s for p in gait.phases] == list(timing.phase_starts_s)
    assert gait.duration_s == timing.duration_s
    (s,) = gait.footsteps
    assert (s.foot, s.lift_off_s, s.touchdown_s, s.lift_height_m) == (
        "left", timing.lift_off_s, timing.touchdown_s, step.lift_height_m)
    assert s.position_m == (0.20, 0.1, 0.0)
    single = gait.phases[2]
    assert (single.kind, single.stance_foot, single.swing_foot) == (
        "single_support", "right", "left")
    polygons = ContactSchedule(gait, LENGTH_M, WIDTH_M).polygons()
    stance = SupportPolygon.hull_of(sole_corners(SOLES["right"], LENGTH_M, WIDTH_M))
    np.testing.assert_array_equal(polygons[2].vertices, stance.vertices)


def test_gait_json_round_trip(walk):
    gait, _ = walk
    assert Gait.from_dict(json.loads(json.dumps(gait.to_dict()))) == gait
    with pytest.raises(ConfigError, match="footsteps"):
        Gait.from_dict({"initial_footholds": [], "phases": []})
    bad = gait.to_dict()
    bad["footsteps"][0]["swing_s"] = 0.5
    with pytest.raises(ConfigError, match=r"gait.footsteps\[0\]"):
        Gait.from_dict(bad)


@pytest.mark.parametrize("case, field", [
    ("two feet in the air", r"footsteps\[1\].lift_off_s"),
    ("gap between phases", "double_support_1'.start_s"),
    ("swing not its footstep's", "phase 'single_support'"),
    ("duplicate names", "gait.phases"),
    ("starts in single support", "kind"),
])
def test_inconsistent_gaits_are_refused(walk, case, field):
    gait, _ = walk
    holds, steps, phases = gait.initial_footholds, list(gait.footsteps), list(gait.phases)
    if case == "two feet in the air":
        steps[1] = Footstep("right", (0.3, -0.1, 0.0), 1.0, 0.5, 0.03)
    elif case == "gap between phases":
        p = phases[3]
        phases[3] = Phase(p.name, p.start_s + 0.01, p.stop_s, p.kind, None, None, 1)
    elif case == "swing not its footstep's":
        p = phases[2]
        phases[2] = Phase(p.name, p.start_s, p.stop_s, p.kind, "left", "right", 0)
    elif case == "duplicate names":
        p = phases[5]
        phases[5] = Phase("double_support_1", p.start_s, p.stop_s, p.kind, None, None, 2)
    else:
        phases = phases[2:]
        p = phases[0]
        phases[0] = Phase(p.name, 0.0, p.stop_s, p.kind, p.stance_foot, p.swing_foot, 0)
    with pytest.raises(ParameterError, match=field):
        Gait(holds, steps, phases)
