"""The divergent component of motion (DCM, the capture point) of a walk, for its figures
and its Rerun recording.

Linear inverted pendulum of constant height z_c: ξ = c + ċ / ω, ω = √(g / z_c) [1/s],
with g the simulated model's gravity (9.81 m/s², the planner's too) and z_c the plan's
``com_height_m``. With the cart-table ZMP p = c − c̈ / ω² it obeys ξ̇ = ω (ξ − p).

* **planned**: the plan's CoM and CoM velocity (exact, no differentiation);
* **simulated**: the recorded whole-robot CoM of MuJoCo's state (``bodies.npz``'s
  ``com_m``), its velocity by central differences on the control ticks. It is the
  simulation's true state, a measurement *of* the walk; no controller reads it (a
  stabilizer estimates its own from the sensors).
"""

from __future__ import annotations

import numpy as np

from rh2_sim.planning.gait_plan import GaitPlan
from rh2_sim.walk.run import WalkResult

__all__ = ["omega_rad_per_s", "dcm_m", "planned_dcm_m", "walk_omega_rad_per_s",
           "simulated_com_velocity_m_per_s", "simulated_dcm_m"]


def omega_rad_per_s(com_height_m: float, gravity_m_per_s2: float) -> float:
    """The pendulum's natural frequency ω = √(g / z_c) [1/s]."""
    if not com_height_m > 0.0 or not gravity_m_per_s2 > 0.0:
        raise ValueError(f"ω needs z_c > 0 and g > 0, got z_c = {com_height_m!r} m, "
                         f"g = {gravity_m_per_s2!r} m/s²")
    return float(np.sqrt(gravity_m_per_s2 / com_height_m))


def dcm_m(com_m: np.ndarray, com_velocity_m_per_s: np.ndarray, omega: float) -> np.ndarray:
    """ξ = c + ċ / ω [m], horizontal (x, y), shape (n, 2), from CoM positions [m] and
    velocities [m/s] of shape (n, ≥ 2)."""
    c = np.asarray(com_m, dtype=float)[:, :2]
    return c + np.asarray(com_velocity_m_per_s, dtype=float)[:, :2] / omega


def _gravity_m_per_s2(result: WalkResult) -> float:
    return float(np.linalg.norm(result.legs.model.opt.gravity))


def walk_omega_rad_per_s(result: WalkResult) -> float:
    """ω [1/s] of ``result``: its model's gravity, its plan's CoM height."""
    return omega_rad_per_s(float(result.plan.metadata["com_height_m"]),
                           _gravity_m_per_s2(result))


def planned_dcm_m(plan: GaitPlan, omega: float) -> np.ndarray:
    """The plan's DCM [m] per plan sample, shape (n_sample, 2)."""
    return dcm_m(plan.com_m, plan.com_velocity_m_per_s, omega)


def simulated_com_velocity_m_per_s(result: WalkResult) -> np.ndarray:
    """Velocity [m/s] of the recorded CoM, central differences over the ticks (one-sided at
    the ends), shape (n_tick, 3)."""
    com = result.bodies.com_m
    if com.shape[0] < 2:
        return np.zeros_like(com)
    return np.gradient(com, result.time_s, axis=0)


def simulated_dcm_m(result: WalkResult) -> np.ndarray:
    """DCM [m] of the simulated robot per tick (MuJoCo's CoM), shape (n_tick, 2)."""
    return dcm_m(result.bodies.com_m, simulated_com_velocity_m_per_s(result),
                 walk_omega_rad_per_s(result))
