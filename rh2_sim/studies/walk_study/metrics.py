"""One walk's row of the walk study: fall, tracking, landings, ZMP, peaks.

Tracking is measured over the walk's maneuver window (:attr:`rh2_sim.walk.WalkResult.
phase_windows_s`) up to its last recorded tick (a fallen walk stops there); peaks over the
whole recording. A value that cannot be measured (a walk that fell before its maneuver,
a landing after the recording) is NaN.
"""

from __future__ import annotations

import math

import numpy as np

from rh2_sim.walk.falls import FallCriteria, detect_fall
from rh2_sim.walk.landings import step_landings
from rh2_sim.walk.phases import stance_masks
from rh2_sim.walk.run import WalkResult
from rh2_sim.walk.zmp import zmp_summary

__all__ = ["walk_row", "row_names", "nan_row", "SUB_DEGREE_DEG"]

SUB_DEGREE_DEG = 1.0
"""A walk is sub-degree when it did not fall and every ankle's max |error| is below this
[deg]."""


def row_names(joint_names: tuple[str, ...]) -> list[str]:
    """The metric columns, in order."""
    names = ["fell", "fall_time_s", "fall_criterion", "diverged", "worst_ankle_deg",
             "worst_knee_deg", "sub_degree", "max_landing_error_m", "zmp_min_margin_m",
             "zmp_inside_fraction", "simulated_s"]
    for j in joint_names:
        names += [f"max_abs_error_deg.{j}", f"rms_error_deg.{j}", f"peak_current_a.{j}",
                  f"peak_spring_torque_nm.{j}"]
    return names


def nan_row(joint_names: tuple[str, ...]) -> dict:
    """The metrics of a walk that could not be simulated (its ``error`` says why)."""
    return {n: (False if n in ("fell", "diverged", "sub_degree") else
                "" if n == "fall_criterion" else math.nan) for n in row_names(joint_names)}


def walk_row(result: WalkResult, criteria: FallCriteria | None = None) -> dict:
    """The metric columns of one walk (:func:`row_names`)."""
    gait, rec = result.plan.gait, result.joints
    stance = stance_masks(gait, result.plan.phase[result.plan_index])
    fall = detect_fall(result.time_s, result.bodies, stance, criteria or FallCriteria())
    start, stop = result.phase_windows_s["maneuver"]
    t = result.time_s
    m = (t >= start - 1e-9) & (t < stop - 1e-9)
    e = np.degrees(rec.error_rad[m, 0])
    names = result.legs.joint_names
    row: dict = {"fell": bool(fall.fell),
                 "fall_time_s": math.nan if fall.time_s is None else float(fall.time_s),
                 "fall_criterion": f"{fall.body} {fall.quantity}" if fall.fell else "",
                 "diverged": bool(result.diverged)}
    max_e = np.abs(e).max(0) if m.any() else np.full(len(names), math.nan)
    rms_e = np.sqrt(np.mean(e ** 2, 0)) if m.any() else np.full(len(names), math.nan)
    ankles = [i for i, n in enumerate(names) if "ankle" in n]
    knees = [i for i, n in enumerate(names) if "knee" in n]
    row["worst_ankle_deg"] = float(np.max(max_e[ankles]))
    row["worst_knee_deg"] = float(np.max(max_e[knees]))
    row["sub_degree"] = bool(not fall.fell and row["worst_ankle_deg"] < SUB_DEGREE_DEG)
    errors = [s["landing_error_m"] for s in step_landings(result)]
    row["max_landing_error_m"] = (math.nan if not errors or any(x is None for x in errors)
                                  else float(max(errors)))
    zmp = zmp_summary(result)
    row["zmp_min_margin_m"] = math.nan if zmp["min_margin_m"] is None \
        else float(zmp["min_margin_m"])
    inside = zmp["single_support_inside_fraction"]
    row["zmp_inside_fraction"] = math.nan if inside is None else float(inside)
    row["simulated_s"] = float(t.size * result.config.scenario.timing.control_dt_s)
    cur = np.abs(rec.current_a[:, 0]).max(0)
    spring = np.abs(rec.spring_torque_nm[:, 0]).max(0)
    for j, n in enumerate(names):
        row[f"max_abs_error_deg.{n}"] = float(max_e[j])
        row[f"rms_error_deg.{n}"] = float(rms_e[j])
        row[f"peak_current_a.{n}"] = float(cur[j])
        row[f"peak_spring_torque_nm.{n}"] = float(spring[j])
    return row
