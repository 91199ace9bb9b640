"""The fall detector's stance slip (rh2_sim/walk/falls.py) on synthetic sole tracks: a sole
sliding on the floor under load is a fall; a foot that moves while the plan calls it
stance but it is still in the air (a late landing) or already unloaded (an early lift)
is not; ``min_stance_force_n = 0`` gives the detector without the force threshold."""

from __future__ import annotations

import numpy as np
import pytest

from rh2_sim.errors import ParameterError
from rh2_sim.walk.bodies import BodyRecording
from rh2_sim.walk.falls import FallCriteria, detect_fall

N = 100
DT_S = 0.01


def _bodies(left_xy_m: np.ndarray, left_force_n: np.ndarray) -> BodyRecording:
    """A robot upright, the right sole still and loaded, the left sole along
    ``left_xy_m`` (N, 2) carrying ``left_force_n`` (N,)."""
    left = np.zeros((N, 3))
    left[:, :2] = left_xy_m
    right = np.tile([0.0, -0.2, 0.0], (N, 1))
    return BodyRecording(
        body_names=("trunk",), body_position_m=np.zeros((N, 1, 3)),
        body_quaternion_wxyz=np.tile([1.0, 0.0, 0.0, 0.0], (N, 1, 1)), left_sole_m=left,
        right_sole_m=right, com_m=np.zeros((N, 3)), trunk_tilt_rad=np.zeros(N),
        left_normal_force_n=np.asarray(left_force_n, dtype=float),
        right_normal_force_n=np.full(N, 300.0), foreign_contact_body=np.full(N, -1))


STANCE = {"left": np.ones(N, dtype=bool), "right": np.ones(N, dtype=bool)}
TIME_S = np.arange(N) * DT_S


def test_a_loaded_sole_sliding_on_the_floor_is_a_fall():
    xy = np.zeros((N, 2))
    xy[:, 1] = np.linspace(0.0, 0.008, N)  # 8 mm sideways while carrying 300 N
    report = detect_fall(TIME_S, _bodies(xy, np.full(N, 300.0)), STANCE)
    assert report.fell and report.body == "left_sole"
    # the first tick beyond 5 mm: 0.008 m · k / (N − 1) > 0.005
    assert report.time_s == pytest.approx(TIME_S[int(np.ceil(0.005 / 0.008 * (N - 1)))])
    assert report.max_stance_slip_m["left"] == pytest.approx(0.008)


def test_a_late_foot_moving_in_the_air_then_landing_still_is_not_a_slip():
    """Planned stance from tick 0, but the foot lands at tick 60: it moves 8 mm in the air
    (unloaded) and stays put once it carries its load."""
    xy = np.zeros((N, 2))
    xy[:60, 0] = np.linspace(-0.008, 0.0, 60)
    force = np.where(np.arange(N) >= 60, 400.0, 0.0)
    report = detect_fall(TIME_S, _bodies(xy, force), STANCE)
    assert not report.fell
    assert report.max_stance_slip_m["left"] == 0.0
    # without the force threshold (the former detector) the same track is a fall
    old = detect_fall(TIME_S, _bodies(xy, force), STANCE, FallCriteria(min_stance_force_n=0.0))
    assert old.fell and old.body == "left_sole" and old.time_s < TIME_S[60]


def test_the_slip_is_measured_from_where_the_sole_first_carries_its_load():
    """Loaded from tick 30 at x = 3 mm, then sliding to 9 mm by the end: 6 mm of slip on
    the floor (not 9 mm from the planned stance's first tick)."""
    xy = np.zeros((N, 2))
    xy[:30, 0] = np.linspace(0.0, 0.003, 30)
    xy[30:, 0] = np.linspace(0.003, 0.009, N - 30)
    force = np.where(np.arange(N) >= 30, 200.0, 10.0)  # 10 N: touching, below 50 N
    report = detect_fall(TIME_S, _bodies(xy, force), STANCE)
    assert report.fell and report.max_stance_slip_m["left"] == pytest.approx(0.006)


def test_an_unloaded_sole_before_its_lift_off_is_not_a_slip():
    xy = np.zeros((N, 2))
    xy[70:, 1] = np.linspace(0.0, 0.01, N - 70)  # 10 mm once it has let go of the floor
    force = np.where(np.arange(N) < 70, 300.0, 5.0)
    assert not detect_fall(TIME_S, _bodies(xy, force), STANCE).fell


def test_a_negative_force_threshold_is_refused():
    with pytest.raises(ParameterError, match="min_stance_force_n"):
        FallCriteria(min_stance_force_n=-1.0)
