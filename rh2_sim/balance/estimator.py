"""The stabilizer's estimator: CoM error and measured ZMP from what the robot measures,
array-shaped over a leading axis ``n`` (walks of a batch, or the ticks of a recording).

For each foot f the CoM relative to its sole is R_IMU (r_f + J_f (θ_enc − θ_plan)) (the
plan's linearisation at sample s, :mod:`rh2_sim.balance.linearisation`); its error against
the plan's R r_f, averaged over the feet weighted by their measured normal forces, is the
CoM error. The measured ZMP is the feet's F/T centres of pressure
(:func:`rh2_sim.walk.sensors.foot_cop`, sole frames) placed at the planned soles, weighted
by the normal forces; NaN when no foot carries :data:`~rh2_sim.walk.sensors.MIN_NORMAL_FORCE_N`.
"""

from __future__ import annotations

import numpy as np

from rh2_sim.balance.linearisation import PlanLinearisation
from rh2_sim.walk.sensors import MIN_NORMAL_FORCE_N

__all__ = ["estimate", "rotation_wxyz"]


def rotation_wxyz(q: np.ndarray) -> np.ndarray:
    """Rotation matrices (…, 3, 3) of unit quaternions (…, 4) (w, x, y, z)."""
    q = np.asarray(q, dtype=float)
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    w, x, y, z = np.moveaxis(q, -1, 0)
    return np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
        np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
        np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1)],
        -2)


def estimate(lin: PlanLinearisation, sample: np.ndarray, encoder_rad: np.ndarray,
             orientation_wxyz: np.ndarray, normal_force_n: np.ndarray, cop_m: np.ndarray
             ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(CoM error [m] (n, 2), measured ZMP [m] (n, 2), the feet's loads [N] (n, 2): the
    normal force where it is at least the CoP threshold, else 0) from plan samples
    ``sample`` (n,), encoders (n, n_joint), IMU orientations (n, 4) and the feet's F/T
    normal forces (n, 2) and CoPs (n, 2, 2) (sole frames; NaN where unloaded)."""
    s = np.asarray(sample)
    rot = rotation_wxyz(orientation_wxyz)
    dq = encoder_rad - lin.q_rad[s]
    local = lin.com_from_sole_m[s] + np.einsum("nfij,nj->nfi", lin.com_jacobian_m_per_rad[s],
                                               dq)
    world = np.einsum("nab,nfb->nfa", rot, local)
    error = (world - lin.planned_com_from_sole_m[s])[..., :2]
    fz = np.asarray(normal_force_n, dtype=float)
    loaded = np.where(np.isfinite(fz) & (fz >= MIN_NORMAL_FORCE_N), fz, 0.0)
    total = loaded.sum(-1, keepdims=True)
    weight = np.where(total > 0, loaded / np.where(total > 0, total, 1.0), 0.5)
    com_error = np.einsum("nf,nfi->ni", weight, error)
    yaw = lin.sole_yaw_rad[s]
    c, sn = np.cos(yaw), np.sin(yaw)
    cop = np.nan_to_num(cop_m)
    at = lin.sole_xy_m[s] + np.stack([c * cop[..., 0] - sn * cop[..., 1],
                                      sn * cop[..., 0] + c * cop[..., 1]], -1)
    zmp = np.where(total > 0, np.einsum("nf,nfi->ni", weight, at), np.nan)
    return com_error, zmp, loaded
