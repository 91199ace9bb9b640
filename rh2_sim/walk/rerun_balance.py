"""The balance part of a walk's Rerun recording (:func:`rh2_sim.walk.rerun_log.save_rerun`):
footsteps, support polygon, ZMP, DCM, contact forces, pushes and phases.

Entities (timeline ``time``, simulation seconds; world frame, metres, on the floor z = 0
unless said):

* ``world/footsteps/planned`` (static): every planned foothold's sole rectangle at its yaw,
  labelled ``k L``/``k R`` (footstep k, its foot), initial footholds grey;
  ``world/footsteps/landed/<k>``: footstep k's landed sole (the sole frame 0.1 s after
  touchdown), logged at that instant;
* ``world/support_polygon``: the plan's support polygon of the current phase, logged at
  each phase start;
* ``world/zmp/planned``, ``world/zmp/measured`` (ankle F/T; absent while no foot is
  loaded), ``world/dcm/planned``, ``world/dcm/simulated`` (MuJoCo's CoM): points per tick;
* ``world/contact_force/<side>``: per foot the measured floor normal force (its F/T) as a
  vertical arrow at its measured CoP, :data:`FORCE_ARROW_M_PER_N` long per newton (zero
  length while the foot carries no load);
* ``world/push/<k>``: ``[[disturbances]]`` k during its window, an arrow ending at the
  pushed body's centre of mass (where MuJoCo applies it), :data:`PUSH_ARROW_M_PER_N` per
  newton, cleared at its end;
* ``balance/<x|y>/<series>`` [m]: the same planned/measured/simulated ZMP, DCM and CoM
  as time series (the ZMP–DCM–CoM figure's lines);
* ``phases``: a text entry at each phase start (its name, the stance), and a warning at
  the fall if the walk fell (the summary's fall check).

Every per-tick entity is one ``send_columns`` call; the few phase, landing and push events
are logged one by one.
"""

from __future__ import annotations

import numpy as np

from rh2_sim.planning.support import sole_corners
from rh2_sim.walk.dcm import planned_dcm_m, simulated_dcm_m, walk_omega_rad_per_s
from rh2_sim.walk.figures import fall_label, fall_report
from rh2_sim.walk.landings import LANDING_SETTLE_S, step_landings
from rh2_sim.walk.run import WalkResult
from rh2_sim.walk.sensors import SIDES
from rh2_sim.walk.zmp import foot_cop_world_m, measured_zmp_m

__all__ = ["log_balance", "balance_views", "body_com_world_m", "FORCE_ARROW_M_PER_N",
           "PUSH_ARROW_M_PER_N", "BALANCE_ENTITIES"]

FORCE_ARROW_M_PER_N = 0.001
"""Length of a contact force arrow per newton [m/N]: the robot's weight on one foot ≈ 0.6 m,
so the arrow stands out of the leg it runs up."""
PUSH_ARROW_M_PER_N = 0.01
"""Length of a push arrow per newton [m/N]: 60 N = 0.6 m, out of the trunk it ends in."""
_FLOOR_Z_M = 0.001
"""Height the floor drawings float at [m], above the floor box's top face."""
_FOOT_RGB = {"left": (30, 120, 220), "right": (220, 80, 30)}
_ZMP_RGB, _DCM_RGB = (40, 160, 40), (150, 80, 190)
BALANCE_ENTITIES = ("world/footsteps/planned", "world/support_polygon", "world/zmp/planned",
                    "world/zmp/measured", "world/dcm/planned", "world/dcm/simulated",
                    "world/contact_force/left", "world/contact_force/right", "phases")
"""Entities every walk's recording holds (plus landed footsteps, pushes, ``balance/``)."""


def balance_views(rrb) -> list:
    """The blueprint's views of the balance entities: ZMP/DCM/CoM x and y, the phases."""
    return [rrb.TimeSeriesView(origin="balance/x", name="x (sagittal) [m]"),
            rrb.TimeSeriesView(origin="balance/y", name="y (lateral) [m]"),
            rrb.TextLogView(origin="phases", name="phases")]


def _rect(result: WalkResult, xy, yaw_rad: float) -> np.ndarray:
    robot = result.config.scenario.robot
    c = sole_corners(np.asarray(xy, dtype=float), robot.sole_length_m, robot.sole_width_m,
                     yaw_rad)
    c = np.vstack([c, c[:1]])
    return np.column_stack([c, np.full(len(c), _FLOOR_Z_M)])


def _on_floor(xy: np.ndarray) -> np.ndarray:
    return np.column_stack([xy[:, :2], np.full(len(xy), _FLOOR_Z_M)])


def _footsteps(rr, result: WalkResult) -> None:
    gait = result.plan.gait
    strips = [_rect(result, h.position_m, h.yaw_rad) for h in gait.initial_footholds]
    colors = [(150, 150, 150)] * len(strips)
    labels = [f"initial {h.foot}" for h in gait.initial_footholds]
    for k, s in enumerate(gait.footsteps):
        strips.append(_rect(result, s.position_m, s.yaw_rad))
        colors.append(_FOOT_RGB[s.foot])
        labels.append(f"{k + 1} {s.foot[0].upper()}")
    rr.log("world/footsteps/planned", rr.LineStrips3D(strips, colors=colors, labels=labels,
                                                       radii=0.002), static=True)
    for k, land in enumerate(step_landings(result)):
        if land["landed_position_m"] is None:
            continue
        rr.set_time("time", duration=land["touchdown_s"] + LANDING_SETTLE_S)
        rr.log(f"world/footsteps/landed/{k + 1}", rr.LineStrips3D(
            [_rect(result, land["landed_position_m"], np.radians(land["landed_yaw_deg"]))],
            colors=[_FOOT_RGB[land["foot"]]], radii=0.004,
            labels=[f"{k + 1}: {1e3 * land['landing_error_m']:.1f} mm"]))


def _phases(rr, result: WalkResult) -> None:
    plan, o = result.plan, result.config.settle_s
    gait = plan.gait
    texts, starts = [], []
    for p in gait.phases:
        if p.stop_s <= p.start_s:
            continue
        stance = "both feet" if p.kind == "double_support" else f"{p.stance_foot} foot"
        texts.append(f"{p.name}: {p.kind.replace('_', ' ')} on {stance}")
        starts.append(o + p.start_s)
        k = int(np.searchsorted(plan.time_s, p.start_s - 1e-9))
        poly = plan.support_polygon_m(min(k, plan.n_samples - 1))
        rr.set_time("time", duration=o + p.start_s)
        rr.log("world/support_polygon", rr.LineStrips3D(
            [_on_floor(np.vstack([poly, poly[:1]]))], colors=[(90, 90, 90)], radii=0.003))
    levels = ["INFO"] * len(texts)
    fall = fall_report(result)
    if fall.fell and fall.time_s is not None:
        k = int(np.searchsorted(starts, fall.time_s, side="right"))
        texts.insert(k, fall_label(fall))
        starts.insert(k, fall.time_s)
        levels.insert(k, "WARN")
    rr.send_columns("phases", indexes=[rr.TimeColumn("time", duration=starts)],
                    columns=rr.TextLog.columns(text=texts, level=levels))


def _points(rr, path: str, t: np.ndarray, xy: np.ndarray, rgb) -> None:
    keep = np.isfinite(xy).all(axis=1)
    rr.send_columns(path, indexes=[rr.TimeColumn("time", duration=t[keep])],
                    columns=rr.Points3D.columns(positions=_on_floor(xy[keep])))
    rr.log(path, rr.Points3D.from_fields(colors=[rgb], radii=[0.012]), static=True)


_SERIES_STYLE = {
    "zmp_planned": ("ZMP planned", (130, 210, 130), 1.5),
    "zmp_measured": ("ZMP measured (F/T)", (30, 150, 30), 1.0),
    "com_planned": ("CoM planned", (160, 160, 160), 1.5),
    "com_simulated": ("CoM simulated", (245, 245, 245), 1.5),
    "dcm_planned": ("DCM planned", (200, 160, 240), 1.5),
    "dcm_simulated": ("DCM simulated", (150, 70, 200), 1.5),
}
"""Legend name, colour and width of each ``balance/<axis>/<series>`` (dark background:
planned light, measured/simulated saturated)."""


def _series(rr, result: WalkResult, series: dict[str, np.ndarray]) -> None:
    t = result.time_s
    for name, xy in series.items():
        label, rgb, width = _SERIES_STYLE[name]
        for i, axis in enumerate("xy"):
            keep = np.isfinite(xy[:, i])
            path = f"balance/{axis}/{name}"
            rr.send_columns(path, indexes=[rr.TimeColumn("time", duration=t[keep])],
                            columns=rr.Scalars.columns(scalars=xy[keep, i]))
            rr.log(path, rr.SeriesLines(colors=[rgb], widths=[width], names=[label]),
                   static=True)


def _forces(rr, result: WalkResult) -> None:
    times = [rr.TimeColumn("time", duration=result.time_s)]
    for j, side in enumerate(SIDES):
        cop = foot_cop_world_m(result, side)
        loaded = np.isfinite(cop).all(axis=1)
        origin = np.where(loaded[:, None], cop, result.bodies.sole_m(side)[:, :2])
        fz = np.where(loaded, result.sensors.foot_normal_force_n[:, j], 0.0)
        vectors = np.zeros((fz.size, 3))
        vectors[:, 2] = FORCE_ARROW_M_PER_N * fz
        rr.send_columns(f"world/contact_force/{side}", indexes=times,
                        columns=rr.Arrows3D.columns(origins=_on_floor(origin), vectors=vectors))
        rr.log(f"world/contact_force/{side}", rr.Arrows3D.from_fields(
            colors=[_FOOT_RGB[side]], radii=[0.008]), static=True)


def body_com_world_m(position_m: np.ndarray, quaternion_wxyz: np.ndarray,
                     com_offset_m: np.ndarray) -> np.ndarray:
    """World position [m] of a body's centre of mass from its frame's positions (n, 3) [m]
    and orientations (n, 4) (w, x, y, z) and its CoM in the body frame (3,) [m] (MuJoCo's
    ``body_ipos``): p + R(q) c, shape (n, 3)."""
    w, u = quaternion_wxyz[:, :1], quaternion_wxyz[:, 1:]
    c = np.broadcast_to(np.asarray(com_offset_m, dtype=float), u.shape)
    t = 2.0 * np.cross(u, c)  # R(q) c = c + w t + u × t with t = 2 u × c (unit q)
    return position_m + c + w * t + np.cross(u, t)


def _pushes(rr, result: WalkResult) -> None:
    t = result.time_s
    names = result.bodies.body_names
    for k, push in enumerate(result.config.scenario.disturbances):
        path = f"world/push/{k}"
        stop = push.start_s + push.duration_s
        sel = (t >= push.start_s - 1e-9) & (t < stop - 1e-9)
        if not sel.any() or push.body not in names:
            continue
        b = names.index(push.body)
        target = body_com_world_m(result.bodies.body_position_m[sel, b],
                                  result.bodies.body_quaternion_wxyz[sel, b],
                                  result.legs.model.body(push.body).ipos)
        vector = np.tile(PUSH_ARROW_M_PER_N * np.asarray(push.force_n), (int(sel.sum()), 1))
        rr.send_columns(path, indexes=[rr.TimeColumn("time", duration=t[sel])],
                        columns=rr.Arrows3D.columns(origins=target - vector, vectors=vector))
        rr.log(path, rr.Arrows3D.from_fields(
            colors=[(230, 30, 30)], radii=[0.01],
            labels=[f"push {np.linalg.norm(push.force_n):g} N on {push.body}"]), static=True)
        rr.set_time("time", duration=stop)
        rr.log(path, rr.Clear(recursive=False))


def log_balance(rr, result: WalkResult) -> None:
    """Log the balance entities of ``result`` into the active recording."""
    plan, t = result.plan, result.time_s
    idx = result.plan_index
    zmp_plan, com_plan = plan.zmp_m[idx], plan.com_m[idx, :2]
    dcm_plan = planned_dcm_m(plan, walk_omega_rad_per_s(result))[idx]
    zmp, dcm = measured_zmp_m(result), simulated_dcm_m(result)
    _footsteps(rr, result)
    _phases(rr, result)
    _points(rr, "world/zmp/planned", t, zmp_plan, _ZMP_RGB)
    _points(rr, "world/zmp/measured", t, zmp, (120, 220, 120))
    _points(rr, "world/dcm/planned", t, dcm_plan, _DCM_RGB)
    _points(rr, "world/dcm/simulated", t, dcm, (200, 150, 230))
    _series(rr, result, {"zmp_planned": zmp_plan, "zmp_measured": zmp,
                         "com_planned": com_plan, "com_simulated": result.bodies.com_m[:, :2],
                         "dcm_planned": dcm_plan, "dcm_simulated": dcm})
    _forces(rr, result)
    _pushes(rr, result)
    rr.reset_time()
