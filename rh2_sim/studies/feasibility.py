"""How large a sine the nominal joint can follow without saturating its motor
(docs/paper-readings.md §14).

Steady state, linear part by phasors. For perfect tracking θ_l = A sin(ωt) the link needs
the spring torque ``τ_s = J_l θ̈_l`` (Eq. 7), so the transmission output leads it by the
spring's stretch, ``θ_t = θ_l + τ_s / c = A (1 − J_l ω² / c) sin(ωt)`` (negative above the
antiresonance √(c/J_l)), the motor turns ``θ_m = N θ_t`` and must produce
``τ_m = J_m θ̈_m + b_m θ̇_m + τ_s / N`` (b_m the motor-side viscous coefficient), i.e. the
current ``i = τ_m / (α_m K_t)`` and the voltage ``V = (R + jωL) i + jω K_b θ_m``.

The load τ_l = A_d sin(ω_d t) is not rejected (that would need the motor to swing the spring
at ω_d, far beyond the supply): the motor holds still at ω_d and the link responds
passively, ``θ_l,d = −A_d / (c − J_l ω_d²)``, which costs the current of the spring torque
``c θ_l,d / N``. Coulomb friction costs at most ``R (C_t + |ΔC_t|) / (α_m K_t)``.
Peak voltage ≤ sum of the three magnitudes; it is linear in A.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from rh2_sim.params import JointFixtureParams

__all__ = ["VoltageBudget", "feasible_amplitude_rad", "ideal_setpoint_per_rad", "voltage_budget"]


@dataclass(frozen=True)
class VoltageBudget:
    """Peak terminal voltage needed to follow the reference [V], by cause."""

    reference_v_per_rad: float
    """|V| per rad of reference amplitude at f_u [V/rad]."""
    load_v: float
    """|V| to hold the motor against the passive link's spring torque at f_d [V]."""
    coulomb_v: float
    """Upper bound of the voltage spent on Coulomb friction [V]."""
    supply_v: float
    """E·|u_m|max [V]."""
    load_error_amplitude_rad: float
    """|θ_l,d|: the link's passive response to the load, an error floor [rad]."""

    def peak_v(self, amplitude_rad: float) -> float:
        """Peak |V| for reference amplitude ``amplitude_rad`` [V]."""
        return self.reference_v_per_rad * amplitude_rad + self.load_v + self.coulomb_v


def voltage_budget(params: JointFixtureParams, reference_frequency_hz: float,
                   load_amplitude_nm: float, load_frequency_hz: float) -> VoltageBudget:
    """The :class:`VoltageBudget` of ``params`` for the given reference and load."""
    act = params.actuator
    m, g, fr = act.motor, act.gear, act.friction
    c, j_l, n = act.stiffness_nm_per_rad, params.link_inertia_kg_m2, g.ratio
    kt = g.torque_transfer * m.torque_constant_nm_per_a
    b_m = fr.motor_viscous_nm_s_per_rad(n, g.torque_transfer)
    w = 2.0 * math.pi * reference_frequency_hz
    s = 1j * w
    tau_s = j_l * s * s  # per rad of θ_l, phasor
    theta_m = n * (1.0 + tau_s / c)
    tau_m = (m.rotor_inertia_kg_m2 * s * s + b_m * s) * theta_m + tau_s / n
    v_ref = (m.resistance_ohm + s * m.inductance_h) * tau_m / kt + s * m.back_emf_v_s_per_rad \
        * theta_m
    wd = 2.0 * math.pi * load_frequency_hz
    theta_d = load_amplitude_nm / abs(c - j_l * wd * wd)
    i_load = c * theta_d / n / kt
    v_load = abs(m.resistance_ohm + 1j * wd * m.inductance_h) * i_load
    v_coul = m.resistance_ohm * (fr.coulomb_nm + abs(fr.coulomb_asymmetry_nm)) / kt
    return VoltageBudget(abs(v_ref), v_load, v_coul, m.max_voltage_v, theta_d)


def feasible_amplitude_rad(budget: VoltageBudget, headroom: float = 0.8) -> float:
    """Largest A_u with ``peak_v(A_u) ≤ headroom · E`` [rad] (0 if none)."""
    spare = headroom * budget.supply_v - budget.load_v - budget.coulomb_v
    return max(spare, 0.0) / budget.reference_v_per_rad


def ideal_setpoint_per_rad(params: JointFixtureParams, frequency_hz: float) -> complex:
    """Set-point phasor v/θ_d [-] that makes the nominal linear joint follow θ_d exactly.

    The exact inverse of driver + motor + spring + link at one frequency: the motor path
    of the module docstring gives θ_m and V; the driver's law (``DriveParams``, design =
    actual, feedforward the exact derivatives of r = N v) ``V = K_b s r + (R J_m/K_t)
    (s² r + (K_D s + K_P + K_I/s)(r − θ_m))`` is solved for r. Coulomb friction, the
    command hold and the bus delays are not in it.
    """
    act = params.actuator
    m, g, fr = act.motor, act.gear, act.friction
    c, j_l, n = act.stiffness_nm_per_rad, params.link_inertia_kg_m2, g.ratio
    kt = g.torque_transfer * m.torque_constant_nm_per_a
    b_m = fr.motor_viscous_nm_s_per_rad(n, g.torque_transfer)
    s = 1j * 2.0 * math.pi * frequency_hz
    tau_s = j_l * s * s
    theta_m = n * (1.0 + tau_s / c)
    tau_m = (m.rotor_inertia_kg_m2 * s * s + b_m * s) * theta_m + tau_s / n
    v = (m.resistance_ohm + s * m.inductance_h) * tau_m / kt + s * m.back_emf_v_s_per_rad \
        * theta_m
    k_p, k_i, k_d = act.drive.gains
    pid = k_d * s + k_p + k_i / s
    a = m.resistance_ohm * m.rotor_inertia_kg_m2 / m.torque_constant_nm_per_a
    r = (v + a * pid * theta_m) / (m.back_emf_v_s_per_rad * s + a * (s * s + pid))
    return complex(r / n)
