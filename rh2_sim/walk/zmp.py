"""The measured ZMP of a walk, from the feet's F/T readings only
(:mod:`rh2_sim.walk.sensors`): combined over the feet, and its place in the stance sole
during single support.

The combined ZMP puts each loaded foot's CoP at its planned sole position (the footholds
the controllers were given: what the robot knows of where its feet are; the soles are flat
with zero yaw, as the plan's are) and weighs them by their measured normal forces:
p = Σ f_z,i (s_i + c_i) / Σ f_z,i.
"""

from __future__ import annotations

import numpy as np

from rh2_sim.npz_header import ArraySpec
from rh2_sim.walk.metrics import foot_reference_m
from rh2_sim.walk.phases import stance_masks
from rh2_sim.walk.run import WalkResult
from rh2_sim.walk.sensors import SIDES

__all__ = ["measured_zmp_m", "sole_margin_m", "zmp_summary", "MEASURED_ZMP_ARRAY"]

MEASURED_ZMP_ARRAY = ArraySpec("m", ("tick", "xy"),
                               "measured ZMP from the feet's F/T at their planned soles, "
                               "world; NaN when no foot is loaded")
"""``sensors.npz``'s ``zmp_m``."""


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
        point = foot_reference_m(result, side)[:, :2] + np.nan_to_num(cop)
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
