"""The stabilizer's estimator: CoM error and measured ZMP of one control tick from what the
robot measures.

For each foot f the CoM relative to its sole is R_IMU (r_f + J_f (θ_enc − θ_plan)) (the
plan's linearisation at sample s, :mod:`rh2_sim.balance.linearisation`); its error against
the plan's R r_f, averaged over the feet weighted by their measured normal forces, is the
CoM error. The measured ZMP is the feet's F/T centres of pressure
(:func:`rh2_sim.walk.sensors.foot_cop`, sole frames) placed at the planned soles, weighted
by the normal forces; NaN when no foot carries :data:`~rh2_sim.walk.sensors.MIN_NORMAL_FORCE_N`.

Per tick, on Python floats except the two contractions (``numpy.einsum``): the closed
loop calls it every 2.4 ms, and numpy's per-call overhead on arrays of 2–12 elements
would cost more than the arithmetic (docs/performance.md).
"""

from __future__ import annotations

import math
import sys

import numpy as np

from rh2_sim.balance.linearisation import PlanLinearisation
from rh2_sim.walk.sensors import MIN_NORMAL_FORCE_N

__all__ = ["estimate_tick", "rotation_wxyz"]

_LARGEST = sys.float_info.max


def rotation_wxyz(q) -> np.ndarray:
    """Rotation matrix (3, 3) of the quaternion ``q`` (w, x, y, z) (normalised first)."""
    w, x, y, z = (float(v) for v in q)
    norm = math.sqrt(w * w + x * x + y * y + z * z)
    w, x, y, z = w / norm, x / norm, y / norm, z / norm
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def _finite(v: float) -> float:
    """numpy.nan_to_num of one float: NaN → 0, ±inf → ± the largest float."""
    if v != v:
        return 0.0
    return v if abs(v) <= _LARGEST else math.copysign(_LARGEST, v)


def estimate_tick(lin: PlanLinearisation, sample: int, encoder_rad: np.ndarray,
                  orientation_wxyz, normal_force_n, cop_m
                  ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(CoM error [m] (1, 2), measured ZMP [m] (1, 2), the feet's loads [N] (1, 2): the
    normal force where it is at least the CoP threshold, else 0) at plan sample
    ``sample`` from the encoders (n_joint,), the IMU orientation (4,) and the feet's F/T
    normal forces (2,) and CoPs (2, 2) (sole frames; NaN where unloaded)."""
    s = sample
    local = lin.com_from_sole_m[s] + np.einsum(
        "fij,j->fi", lin.com_jacobian_m_per_rad[s], encoder_rad - lin.q_rad[s])
    world = np.einsum("ab,fb->fa", rotation_wxyz(orientation_wxyz), local)
    (ex0, ey0, _), (ex1, ey1, _) = (world - lin.planned_com_from_sole_m[s]).tolist()
    l0, l1 = (v if math.isfinite(v) and v >= MIN_NORMAL_FORCE_N else 0.0
              for v in np.asarray(normal_force_n, dtype=float).tolist())
    total = l0 + l1
    w0, w1 = (l0 / total, l1 / total) if total > 0 else (0.5, 0.5)
    com_error = np.array([[w0 * ex0 + w1 * ex1, w0 * ey0 + w1 * ey1]])
    loaded = np.array([[l0, l1]])
    if not total > 0:
        return com_error, np.full((1, 2), np.nan), loaded
    at = []
    for (px, py), yaw, (cx, cy) in zip(lin.sole_xy_m[s].tolist(), lin.sole_yaw_rad[s].tolist(),
                                       np.asarray(cop_m).tolist(), strict=True):
        c, sn = math.cos(yaw), math.sin(yaw)
        cx, cy = _finite(cx), _finite(cy)
        at.append((px + (c * cx - sn * cy), py + (sn * cx + c * cy)))
    (ax0, ay0), (ax1, ay1) = at
    return com_error, np.array([[w0 * ax0 + w1 * ax1, w0 * ay0 + w1 * ay1]]), loaded
