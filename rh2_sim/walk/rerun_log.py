"""Record a walk into a Rerun ``.rrd`` file with a default blueprint (rerun-sdk 0.41).

Entities: ``world/robot/<body>`` (transform over time; its geoms as static shapes),
``world/com`` and ``world/<side>_sole`` (points over time) with planned paths as static
line strips, ``joints/<joint>/{reference,actual}`` [deg], ``load/<joint>`` [N·m],
``current/<joint>`` [A], and the balance entities of :mod:`rh2_sim.walk.rerun_balance`
(footsteps, support polygon, ZMP, DCM, contact forces, pushes, phases); with the thermal
model on ``temperature/<joint>`` [°C] (winding) and a panel of them. Timeline ``time``
(seconds of simulation). Rerun is imported here only, when a recording is asked for.
"""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np

from rh2_sim.walk.metrics import foot_reference_m
from rh2_sim.walk.phases import swing_foot
from rh2_sim.walk.rerun_balance import balance_views, log_balance
from rh2_sim.walk.run import WalkResult

__all__ = ["save_rerun"]

_KEY_JOINTS = ("knee", "ankle_pitch", "ankle_roll")


def _blueprint(rrb, swing: str, thermal: bool = False):
    """The default layout: the 3-D view (its eye follows the trunk from behind on the
    robot's right, so the robot stays in view however far it walks), the swing leg's
    joints and the loads, the balance series and the phase log."""
    series = [rrb.TimeSeriesView(origin=f"joints/{swing}_{j}", name=f"{swing} {j} [deg]")
              for j in _KEY_JOINTS]
    series.append(rrb.TimeSeriesView(origin="load", name="loads [N·m]"))
    if thermal:
        series.append(rrb.TimeSeriesView(origin="temperature",
                                         name="winding temperature [°C]"))
    eye = rrb.EyeControls3D(position=[-1.2, -1.6, 1.3], look_target=[0.0, 0.0, 0.4],
                            eye_up=[0.0, 0.0, 1.0], tracking_entity="world/robot/trunk")
    return rrb.Blueprint(rrb.Horizontal(
        rrb.Spatial3DView(origin="world", name="RH-2", eye_controls=eye),
        rrb.Vertical(*series),
        rrb.Vertical(*balance_views(rrb)),
        column_shares=[3, 2, 2]), collapse_panels=True)


def _static_geometry(rr, result: WalkResult) -> None:
    """Each body's geoms as static shapes in the body frame: boxes and cylinders as
    themselves, any other type as its bounding box."""
    m = result.legs.model
    for g in range(m.ngeom):
        b = int(m.geom_bodyid[g])
        if b == 0 or m.geom_type[g] == mujoco.mjtGeom.mjGEOM_PLANE:
            continue
        half = m.geom_aabb[g, 3:]
        if np.min(half) <= 0 or m.body_mass[b] < 1e-6:
            continue
        w, x, y, z = m.geom_quat[g]
        pose = dict(quaternions=[rr.Quaternion(xyzw=[x, y, z, w])],
                    colors=[tuple(int(255 * c) for c in m.geom_rgba[g, :3])],
                    fill_mode="solid")
        size = m.geom_size[g]
        if m.geom_type[g] == mujoco.mjtGeom.mjGEOM_CYLINDER:
            shape = rr.Cylinders3D(lengths=[2 * size[1]], radii=[size[0]],
                                   centers=[m.geom_pos[g]], **pose)
        else:
            box = size if m.geom_type[g] == mujoco.mjtGeom.mjGEOM_BOX else half
            shape = rr.Boxes3D(centers=[m.geom_pos[g]], half_sizes=[box], **pose)
        rr.log(f"world/robot/{m.body(b).name}/geom{g}", shape, static=True)
    gait = result.plan.gait
    holds = np.array([h.position_m[:2] for h in gait.initial_footholds]
                     + [s.position_m[:2] for s in gait.footsteps])
    lo = np.minimum([-0.4, -0.4], holds.min(axis=0) - 0.25)  # the step's floor, or more
    hi = np.maximum([0.6, 0.4], holds.max(axis=0) + 0.25)
    rr.log("world/floor", rr.Boxes3D(centers=[[*(0.5 * (lo + hi)), -0.005]],
                                     half_sizes=[[*(0.5 * (hi - lo)), 0.005]],
                                     colors=[(200, 200, 205)]), static=True)


def save_rerun(result: WalkResult, path: str | Path) -> Path:
    """Write ``path`` (``.rrd``) for ``result``."""
    import rerun as rr
    import rerun.blueprint as rrb

    swing = swing_foot(result.plan.gait)
    rec = rr.RecordingStream("rh2_sim_walk")
    thermal = result.winding_temperature_c
    rec.save(str(path), default_blueprint=_blueprint(rrb, swing, thermal is not None))
    with rec:
        _static_geometry(rr, result)
        t = result.time_s
        times = [rr.TimeColumn("time", duration=t)]
        b = result.bodies
        for i, name in enumerate(b.body_names):
            if name.endswith("_rotor"):
                continue
            q = b.body_quaternion_wxyz[:, i]
            rr.send_columns(f"world/robot/{name}", indexes=times,
                            columns=rr.Transform3D.columns(
                                translation=b.body_position_m[:, i],
                                quaternion=q[:, [1, 2, 3, 0]]))
        rr.send_columns("world/com", indexes=times,
                        columns=rr.Points3D.columns(positions=b.com_m))
        rr.log("world/com_plan", rr.LineStrips3D([result.plan.com_m], colors=[(0, 0, 0)]),
               static=True)
        for side, color in (("left", (30, 120, 220)), ("right", (220, 80, 30))):
            rr.send_columns(f"world/{side}_sole", indexes=times,
                            columns=rr.Points3D.columns(positions=b.sole_m(side)))
            rr.log(f"world/{side}_sole_plan",
                   rr.LineStrips3D([foot_reference_m(result, side)], colors=[color]),
                   static=True)
        jr = result.joints
        for j, name in enumerate(result.legs.joint_names):
            for key, arr in (("reference", jr.reference_rad), ("actual", jr.link_rad)):
                rr.send_columns(f"joints/{name}/{key}", indexes=times,
                                columns=rr.Scalars.columns(scalars=np.degrees(arr[:, 0, j])))
            rr.send_columns(f"load/{name}", indexes=times,
                            columns=rr.Scalars.columns(scalars=jr.spring_torque_nm[:, 0, j]))
            rr.send_columns(f"current/{name}", indexes=times,
                            columns=rr.Scalars.columns(scalars=jr.current_a[:, 0, j]))
            rr.send_columns(f"error/{name}", indexes=times, columns=rr.Scalars.columns(
                scalars=np.degrees(jr.error_rad[:, 0, j])))
            if thermal is not None:
                rr.send_columns(f"temperature/{name}", indexes=times,
                                columns=rr.Scalars.columns(scalars=thermal[:, j]))
        rr.log("joints", rr.SeriesLines(widths=1.5), static=True)
        log_balance(rr, result)
    rec.flush()
    rec.disconnect()
    return Path(path)
