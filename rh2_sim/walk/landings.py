"""Where each footstep of a walk landed, and where the base ended: the summary's ``steps``
and ``base`` blocks, from the recorded bodies (the simulation's true state: a measurement
of the walk, not something the robot's controllers read)."""

from __future__ import annotations

import math

import numpy as np

from rh2_sim.walk.run import WalkResult

__all__ = ["LANDING_SETTLE_S", "yaw_rad", "sole_yaw_rad", "step_landings", "base_summary"]

LANDING_SETTLE_S = 0.1
"""A footstep's landed foothold is measured this long after its planned touchdown [s]
(the foot has settled; it stays on the ground until its next lift-off, at least one swing
of the other foot later)."""


def yaw_rad(quat_wxyz: np.ndarray) -> np.ndarray:
    """Heading about the world vertical [rad] of orientations (w, x, y, z), shape (..., 4):
    the angle of the frame's x axis projected on the floor, in (−π, π]."""
    w, x, y, z = np.moveaxis(np.asarray(quat_wxyz, dtype=float), -1, 0)
    return np.arctan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def _mul_wxyz(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Hamilton product a ⊗ b of quaternions (w, x, y, z), ``a`` shape (..., 4), ``b`` (4,)."""
    aw, ax, ay, az = np.moveaxis(a, -1, 0)
    bw, bx, by, bz = b
    return np.stack([aw * bw - ax * bx - ay * by - az * bz,
                     aw * bx + ax * bw + ay * bz - az * by,
                     aw * by - ax * bz + ay * bw + az * bx,
                     aw * bz + ax * by - ay * bx + az * bw], axis=-1)


def sole_yaw_rad(result: WalkResult, side: str) -> np.ndarray:
    """Heading [rad] of ``side``'s sole frame (its MuJoCo site) at each tick, shape (n_tick,):
    the recorded orientation of the site's body composed with the site's fixed offset."""
    model = result.legs.model
    site = model.site(f"{side}_sole")
    body = int(site.bodyid[0])
    quat = result.bodies.body_quaternion_wxyz[:, body - 1]  # recording: body id = index + 1
    return yaw_rad(_mul_wxyz(quat, np.asarray(site.quat, dtype=float)))


def _wrap_deg(angle_deg: float) -> float:
    """``angle_deg`` wrapped into [−180, 180) [deg]."""
    return (angle_deg + 180.0) % 360.0 - 180.0


def step_landings(result: WalkResult, fall_time_s: float | None = None) -> list[dict]:
    """Per footstep of the plan's gait, in order: ``foot``; ``lift_off_s``, ``touchdown_s``
    [s] in simulation time (plan time + the settle: the clock of ``[[disturbances]]``'
    ``start_s``); ``planned_position_m`` [x, y] [m] and ``planned_yaw_deg`` [deg] (the
    footstep's); ``landed_position_m`` [x, y] [m] and ``landed_yaw_deg`` [deg] (the sole
    frame's, at the first tick ≥ touchdown + :data:`LANDING_SETTLE_S`); ``landing_error_m``
    [m] (norm of the xy difference) and ``landing_yaw_error_deg`` [deg] (landed − planned,
    wrapped into [−180, 180)). The landed fields are ``null`` when the recording stops
    before that instant (a shortened or diverged run): a landing that was not measured is
    not reported. ``after_fall``: True when the run fell (``fall_time_s`` [s], simulation
    time, ``None`` if it did not) at or before that measurement instant, so the landing was
    measured on a robot already falling (False otherwise)."""
    settle = result.config.settle_s
    t = result.time_s
    out = []
    for step in result.plan.gait.footsteps:
        lift_off, touchdown = settle + step.lift_off_s, settle + step.touchdown_s
        planned = [float(step.position_m[0]), float(step.position_m[1])]
        planned_yaw = math.degrees(step.yaw_rad)
        row: dict = {"foot": step.foot, "lift_off_s": lift_off, "touchdown_s": touchdown,
                     "planned_position_m": planned, "planned_yaw_deg": planned_yaw,
                     "landed_position_m": None, "landed_yaw_deg": None,
                     "landing_error_m": None, "landing_yaw_error_deg": None,
                     "after_fall": (fall_time_s is not None
                                    and fall_time_s <= touchdown + LANDING_SETTLE_S)}
        k = int(np.searchsorted(t, touchdown + LANDING_SETTLE_S - 1e-9))
        if k < t.size:
            xy = result.bodies.sole_m(step.foot)[k, :2]
            yaw = math.degrees(float(sole_yaw_rad(result, step.foot)[k]))
            row.update(landed_position_m=[float(xy[0]), float(xy[1])], landed_yaw_deg=yaw,
                       landing_error_m=float(np.hypot(*(xy - planned))),
                       landing_yaw_error_deg=_wrap_deg(yaw - planned_yaw))
        out.append(row)
    return out


def base_summary(result: WalkResult) -> dict:
    """The trunk at the last recorded tick: ``final_position_m`` [x, y, z] [m] (its body
    frame origin, world) and ``final_yaw_deg`` [deg] (its heading)."""
    bodies = result.bodies
    trunk = bodies.body_names.index("trunk")
    pos = bodies.body_position_m[-1, trunk]
    return {"final_position_m": [float(v) for v in pos],
            "final_yaw_deg": math.degrees(float(yaw_rad(bodies.body_quaternion_wxyz[-1,
                                                                                   trunk])))}
