"""The measured ZMP of a walk, from the feet's F/T readings only
(:mod:`rh2_sim.walk.sensors`): combined over the feet, and its place in the stance sole
during single support.

The combined ZMP puts each loaded foot's CoP at its planned sole position and yaw (the
footholds the controllers were given: what the robot knows of where its feet are; the
soles are flat, turned by their yaw, as the plan's are) and weighs them by their measured
normal forces: p = Σ f_z,i (s_i + R(ψ_i) c_i) / Σ f_z,i.
"""

from __future__ import annotations

import numpy as np

from rh2_sim.npz_header import ArraySpec
from rh2_sim.planning.contact_schedule import ContactSchedule
from rh2_sim.walk.metrics import foot_reference_m
from rh2_sim.walk.phases import stance_masks
from rh2_sim.walk.run import WalkResult
from rh2_sim.walk.sensors import SIDES

__all__ = ["measured_zmp_m", "sole_margin_m", "zmp_summary", "MEASURED_ZMP_ARRAY",
           "sole_to_world_xy_m", "foot_cop_world_m"]

MEASURED_ZMP_ARRAY = ArraySpec("m", ("tick", "xy"),
                               "measured ZMP from the feet's F/T at their planned soles, "
                               "world; NaN when no foot is loaded")
"""``sensors.npz``'s ``zmp_m``."""


def sole_to_world_xy_m(sole_xy_m: np.ndarray, yaw_rad: np.ndarray,
                       point_m: np.ndarray) -> np.ndarray:
    """World x, y [m] of sole-frame points ``point_m`` (n, 2) of flat soles at ``sole_xy_m``
    (n, ≥ 2) turned by ``yaw_rad`` (n,) [rad] about the vertical: s + R(ψ) p, shape (n, 2).
    Where every yaw is 0 the points are added unturned (bit for bit s + p)."""
    p = np.asarray(point_m, dtype=float)
    yaw = np.asarray(yaw_rad, dtype=float)
    if np.any(yaw != 0.0):
        c, s = np.cos(yaw), np.sin(yaw)
        p = np.column_stack([c * p[:, 0] - s * p[:, 1], s * p[:, 0] + c * p[:, 1]])
    return np.asarray(sole_xy_m, dtype=float)[:, :2] + p


def _planned_sole_yaw_rad(result: WalkResult, side: str) -> np.ndarray:
    """The plan's yaw [rad] of ``side``'s sole at each tick, shape (n_tick,)."""
    plan = result.plan
    robot = result.config.scenario.robot
    schedule = ContactSchedule(plan.gait, robot.sole_length_m, robot.sole_width_m)
    return schedule.sole_yaws(plan.time_s)[side][0][result.plan_index]


def foot_cop_world_m(result: WalkResult, side: str) -> np.ndarray:
    """``side``'s measured CoP (its F/T) in the world [m] per tick, at its planned sole
    position and yaw, shape (n_tick, 2); NaN where the foot carries no load."""
    j = SIDES.index(side)
    cop = result.sensors.foot_cop_m[:, j]
    point = sole_to_world_xy_m(foot_reference_m(result, side), _planned_sole_yaw_rad(
        result, side), np.nan_to_num(cop))
    return np.where(np.isfinite(cop).all(axis=1)[:, None], point, np.nan)


def measured_zmp_m(result: WalkResult) -> np.ndarray:
    """Combined measured ZMP [m] (x, y, world) per tick, shape (n_tick, 2); NaN where no
    foot is loaded."""
    s = result.sensors
    num = np.zeros((result.time_s.size, 2))
    den = np.zeros(result.time_s.size)
    for j, side in enumerate(SIDES):
        cop = s.foot_cop_m[:, j]
        loaded = np.isfinite(cop).all(axis=1)
        fz = np.where(loaded, s.foot_normal_force_n[:, j], 0.0)
        point = np.nan_to_num(foot_cop_world_m(result, side))
        num += fz[:, None] * point
        den += fz
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(den[:, None] > 0, num / den[:, None], np.nan)


def sole_margin_m(result: WalkResult, side: str, cop_m: np.ndarray) -> np.ndarray:
    """Signed distance [m] of sole-frame points ``cop_m`` (…, 2) from the edge of ``side``'s
    sole rectangle (the sole geom, nominal): > 0 inside."""
    m = result.legs.model
    geom, site = m.geom(f"{side}_sole"), m.site(f"{side}_sole")
    centre = (geom.pos - site.pos)[:2]
    half = geom.size[:2]
    d = half - np.abs(cop_m - centre)
    return d.min(axis=-1)


def zmp_summary(result: WalkResult) -> dict:
    """``summary.json``'s ``zmp``: over the ticks of single support (one planned foot on
    the ground), the fraction with the stance foot's measured CoP inside its sole and the
    smallest margin [m] (a foot reading no load counts as outside, NaN margin left out)."""
    gait = result.plan.gait
    on = stance_masks(gait, result.plan.phase[result.plan_index])
    inside, margins, n = 0, [], 0
    for j, side in enumerate(SIDES):
        other = SIDES[1 - j]
        single = on[side] & ~on[other]
        single &= result.time_s >= result.config.settle_s  # the plan's, not the settle's
        if not single.any():
            continue
        margin = sole_margin_m(result, side, result.sensors.foot_cop_m[single, j])
        n += int(single.sum())
        inside += int(np.sum(margin >= 0))  # NaN compares False: outside
        margins.extend(margin[np.isfinite(margin)].tolist())
    return {"source": "measured: ankle F/T readings through the bus (sensors.npz)",
            "single_support_ticks": n,
            "single_support_inside_fraction": inside / n if n else None,
            "min_margin_m": min(margins) if margins else None}
