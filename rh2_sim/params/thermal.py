"""Winding temperature of a DC motor: the two-body (winding/housing) thermal network of a
maxon-style datasheet, and the conditions of one run (ambient and initial temperature).

Equations (docs/plant.md, "Winding temperature"), T in °C, P the copper loss [W]:

    C_w dT_w/dt = i² R(T_w) − (T_w − T_h) / R_th1        (winding)
    C_h dT_h/dt = (T_w − T_h) / R_th1 − (T_h − T_a) / R_th2   (housing)
    R(T) = R_m (1 + α (T − T_ref))

with the datasheet's time constants τ_w = C_w R_th1 (winding) and τ_h = C_h R_th2 (motor).
"""

from __future__ import annotations

from dataclasses import dataclass

from rh2_sim.errors import ParameterError
from rh2_sim.params.validation import check_positive, check_range

__all__ = ["COPPER_TEMPERATURE_COEFFICIENT_PER_K", "ThermalConditions", "ThermalParams"]

COPPER_TEMPERATURE_COEFFICIENT_PER_K = 0.0039
"""α of copper near 25 °C [1/K] (0.00393 for annealed copper)."""

_ABSOLUTE_ZERO_C = -273.15


@dataclass(frozen=True)
class ThermalParams:
    """One motor's datasheet thermal data (maxon catalogue layout). SI units, °C."""

    winding_housing_k_per_w: float
    """Thermal resistance winding–housing R_th1 [K/W]."""
    housing_ambient_k_per_w: float
    """Thermal resistance housing–ambient R_th2 [K/W]."""
    winding_time_constant_s: float
    """Thermal time constant of the winding τ_w = C_w R_th1 [s]."""
    housing_time_constant_s: float
    """Thermal time constant of the motor (housing) τ_h = C_h R_th2 [s]."""
    max_winding_temperature_c: float
    """Maximum permissible winding temperature [°C]."""
    temperature_coefficient_per_k: float = COPPER_TEMPERATURE_COEFFICIENT_PER_K
    """α of the winding's resistance [1/K]."""
    reference_temperature_c: float = 25.0
    """Temperature at which the terminal resistance R_m is given [°C] (datasheets: 25 °C)."""

    def __post_init__(self) -> None:
        check_positive("thermal.winding_housing_k_per_w", self.winding_housing_k_per_w)
        check_positive("thermal.housing_ambient_k_per_w", self.housing_ambient_k_per_w)
        check_positive("thermal.winding_time_constant_s", self.winding_time_constant_s)
        check_positive("thermal.housing_time_constant_s", self.housing_time_constant_s)
        check_range("thermal.max_winding_temperature_c", self.max_winding_temperature_c,
                    _ABSOLUTE_ZERO_C, 1000.0)
        check_range("thermal.temperature_coefficient_per_k", self.temperature_coefficient_per_k,
                    0.0, 0.1)
        check_range("thermal.reference_temperature_c", self.reference_temperature_c,
                    _ABSOLUTE_ZERO_C, 1000.0)

    @property
    def winding_capacity_j_per_k(self) -> float:
        """C_w = τ_w / R_th1 [J/K]."""
        return self.winding_time_constant_s / self.winding_housing_k_per_w

    @property
    def housing_capacity_j_per_k(self) -> float:
        """C_h = τ_h / R_th2 [J/K]."""
        return self.housing_time_constant_s / self.housing_ambient_k_per_w

    @property
    def total_resistance_k_per_w(self) -> float:
        """R_th1 + R_th2 [K/W]: steady-state rise per watt of copper loss."""
        return self.winding_housing_k_per_w + self.housing_ambient_k_per_w

    def resistance_ohm(self, resistance_ohm: float, temperature_c):
        """R(T) = R_m (1 + α (T − T_ref)) [Ω] for the terminal resistance ``resistance_ohm``
        given at the reference temperature (``temperature_c`` scalar or array, °C)."""
        return resistance_ohm * (1.0 + self.temperature_coefficient_per_k
                                 * (temperature_c - self.reference_temperature_c))


@dataclass(frozen=True)
class ThermalConditions:
    """The thermal conditions of one run: the winding-temperature model is on when a run
    has them (``None`` elsewhere: no thermal state, today's numbers)."""

    ambient_c: float = 25.0
    """Ambient temperature T_a [°C]."""
    initial_temperature_c: float | None = None
    """Winding and housing temperature at t = 0 [°C]; ``None``: the ambient."""

    def __post_init__(self) -> None:
        check_range("ambient_c", self.ambient_c, -100.0, 200.0)
        if self.initial_temperature_c is None:
            object.__setattr__(self, "initial_temperature_c", float(self.ambient_c))
        check_range("initial_temperature_c", self.initial_temperature_c, -100.0, 400.0)

    @property
    def start_c(self) -> float:
        """The windings' and housings' temperature at the start [°C] (the initial
        temperature, the ambient when none was given)."""
        return float(self.ambient_c if self.initial_temperature_c is None
                     else self.initial_temperature_c)

    def check_limit(self, where: str, params: ThermalParams) -> None:
        """Raise unless ``params``' winding limit is above the ambient and the start."""
        for name, value in (("ambient_c", self.ambient_c),
                            ("initial_temperature_c", self.start_c)):
            if params.max_winding_temperature_c <= value:
                raise ParameterError(f"{where}.max_winding_temperature_c",
                                     params.max_winding_temperature_c,
                                     f"a limit above {name} = {value:g} °C")
