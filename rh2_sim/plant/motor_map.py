"""Mapping the paper's motor and driver onto MuJoCo's ``<dcmotor>``.

MuJoCo's dcmotor has one motor constant K for torque and back-EMF. To keep the paper's
K_t ≠ K_b (and the torque transfer α_m) exact, the model uses ``K = √(α_m K_t K_b)`` and
scales voltage and current by ``s = √(α_m K_t / K_b)`` (docs/paper-readings.md §7): with the MuJoCo
current ``i' = s i`` and voltage ``V' = s V``,

    L di'/dt = V' − R i' − K dθ_m/dt   ⇔   L di/dt = V − R i − K_b dθ_m/dt
    τ = K i'                            ⇔   τ = α_m K_t i.

The driver's Siciliano loop (:class:`~rh2_sim.params.DriveParams`), designed with the
*design* (datasheet) parameters and acting on the *actual* motor,

    V = K_b,d ṙ + (R_d J_m,d / K_t,d)(r̈ + K_D ė_v + K_P e + K_I ∫e),   e = r − θ_m,

is exactly MuJoCo's on-board controller ``τ_cmd = kp e + kd ė_v + ki ∫e + u_ff`` followed by
``V' = (R/K) τ_cmd + K θ̇_m`` (R, K actual), with

    g  = α_m K_t R_d J_m,d / (R K_t,d)
    kp = g K_P,  ki = g K_I,  kd = g K_D + K²/R,
    u_ff = g r̈ + (α_m K_t / R)(K_b,d − K_b) ṙ,

and the voltage clamp ``|V'| ≤ s E`` equals ``|V| ≤ E``. When design = actual, g = α_m J_m
and the ṙ term vanishes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from rh2_sim.params import ActuatorParams

__all__ = ["MotorMap"]


@dataclass(frozen=True)
class MotorMap:
    """Numbers that put one actuator on a MuJoCo dcmotor. All motor side, SI units."""

    motor_constant: float
    """K = √(α_m K_t K_b) [N·m/A]."""
    scale: float
    """s = √(α_m K_t / K_b) [-]: MuJoCo voltage and current are s × the physical ones."""
    kp: float
    """On-board position gain [N·m/rad]."""
    ki: float
    """On-board integral gain [N·m/(rad·s)]."""
    kd: float
    """On-board velocity gain [N·m·s/rad]."""
    ff_accel_gain: float
    """g [kg·m²]: torque feedforward per motor acceleration set-point."""
    ff_velocity_gain: float
    """Torque feedforward per motor velocity set-point [N·m·s/rad] (design ≠ actual K_b)."""
    voltage_limit: float
    """s·E·|u_m|max: the MuJoCo-side voltage clamp [V]."""
    supply_scaled: float
    """s·E: MuJoCo-side voltage at u_m = 1 [V]."""

    @classmethod
    def build(cls, actual: ActuatorParams, design: ActuatorParams | None = None) -> MotorMap:
        """Map ``actual`` (the plant) driven by a driver designed for ``design``."""
        design = actual if design is None else design
        m, md = actual.motor, design.motor
        alpha = actual.gear.torque_transfer
        k = math.sqrt(alpha * m.torque_constant_nm_per_a * m.back_emf_v_s_per_rad)
        s = math.sqrt(alpha * m.torque_constant_nm_per_a / m.back_emf_v_s_per_rad)
        g = (alpha * m.torque_constant_nm_per_a * md.resistance_ohm * md.rotor_inertia_kg_m2
             / (m.resistance_ohm * md.torque_constant_nm_per_a))
        k_p, k_i, k_d = design.drive.gains
        return cls(
            motor_constant=k,
            scale=s,
            kp=g * k_p,
            ki=g * k_i,
            kd=g * k_d + k * k / m.resistance_ohm,
            ff_accel_gain=g,
            ff_velocity_gain=(alpha * m.torque_constant_nm_per_a / m.resistance_ohm)
            * (md.back_emf_v_s_per_rad - m.back_emf_v_s_per_rad),
            voltage_limit=s * m.max_voltage_v,
            supply_scaled=s * m.supply_voltage_v,
        )
