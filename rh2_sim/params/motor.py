"""DC motor parameters (paper Eq. 1, Table 2: a Maxon RE35-150W)."""

from __future__ import annotations

from dataclasses import dataclass

from rh2_sim.errors import ParameterError
from rh2_sim.params.thermal import ThermalParams
from rh2_sim.params.validation import check_nonnegative, check_positive, check_range

__all__ = ["MotorParams"]


@dataclass(frozen=True)
class MotorParams:
    """Armature-controlled DC motor, paper Eq. 1 (second K_b read as K_t,
    docs/paper-readings.md §5).

    ``L di/dt = -R i + E u_m - K_b dθ_m/dt`` and ``J_m d²θ_m/dt² = α_m K_t i - …``.
    K_t and K_b are kept separate as Table 2 prints them (they should be equal in SI units for
    one motor; docs/paper-readings.md §7).
    """

    resistance_ohm: float = 4.75
    """Terminal resistance R_m [Ω]."""
    inductance_h: float = 1.29e-3
    """Terminal inductance L_m [H]."""
    torque_constant_nm_per_a: float = 0.0758
    """Torque constant K_t [N·m/A]."""
    back_emf_v_s_per_rad: float = 0.0235
    """Back-EMF constant K_b [V·s/rad]."""
    rotor_inertia_kg_m2: float = 6.52e-6
    """Rotor inertia J_m [kg·m²], motor side."""
    supply_voltage_v: float = 24.0
    """Supply voltage E [V] (not in the paper; 24 V is the RE35's nominal voltage)."""
    modulation_limit: float = 1.0
    """Bound on the voltage modulation |u_m| ≤ this (paper: 1), so |V| ≤ E·limit."""
    current_limit_a: float = 0.0
    """Continuous current limit of the driver [A]; 0 disables it (the paper's benchmark)."""
    thermal: ThermalParams | None = None
    """The winding's thermal data (``models/<robot>/actuators.toml`` ``[thermal.<motor>]``);
    ``None``: none known. Used only by a run with thermal conditions (docs/plant.md)."""

    def __post_init__(self) -> None:
        check_positive("motor.resistance_ohm", self.resistance_ohm)
        check_positive("motor.inductance_h", self.inductance_h)
        check_positive("motor.torque_constant_nm_per_a", self.torque_constant_nm_per_a)
        check_positive("motor.back_emf_v_s_per_rad", self.back_emf_v_s_per_rad)
        check_positive("motor.rotor_inertia_kg_m2", self.rotor_inertia_kg_m2)
        check_positive("motor.supply_voltage_v", self.supply_voltage_v)
        check_range("motor.modulation_limit", self.modulation_limit, 1e-9, 1.0)
        check_nonnegative("motor.current_limit_a", self.current_limit_a)
        if self.thermal is not None and not isinstance(self.thermal, ThermalParams):
            raise ParameterError("motor.thermal", self.thermal, "a ThermalParams or None")

    @property
    def max_voltage_v(self) -> float:
        """Largest terminal voltage magnitude E·|u_m|max [V]."""
        return self.supply_voltage_v * self.modulation_limit

    @property
    def electrical_time_constant_s(self) -> float:
        """L_m / R_m [s]."""
        return self.inductance_h / self.resistance_ohm
