"""The paper's Table 2: nominal values and printed stable domains, as data.

Each row maps a symbol to the field it sets. Paths are rooted at ``fixture`` (a
:class:`~rh2_sim.params.JointFixtureParams`), ``bus`` (a :class:`~rh2_sim.params.BusParams`)
or ``signal`` (the benchmark's reference and load signals). Values are in SI units; the
printed units are corrected (docs/paper-readings.md §10: A_d is 25 N·m, not rad).
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["Table2Row", "TABLE2", "table2_row"]


@dataclass(frozen=True)
class Table2Row:
    """One line of Table 2."""

    symbol: str
    """Short name used on the command line and in result files (e.g. ``"R_m"``)."""
    description: str
    path: str
    """Dotted path of the field it sets (``fixture.…``, ``bus.…`` or ``signal.…``)."""
    nominal: float
    lower: float
    """Lower bound of the paper's stable domain."""
    upper: float
    """Upper bound of the paper's stable domain."""
    unit: str


TABLE2: tuple[Table2Row, ...] = (
    Table2Row("R_m", "Motor terminal resistance", "fixture.actuator.motor.resistance_ohm",
              4.75, 4.20, 6.69, "Ω"),
    Table2Row("L_m", "Terminal inductance", "fixture.actuator.motor.inductance_h",
              1.29e-3, 1.04e-3, 4.74e-3, "H"),
    Table2Row("K_b", "Back EMF constant", "fixture.actuator.motor.back_emf_v_s_per_rad",
              0.0235, 0.0, 13.76, "V·s/rad"),
    Table2Row("K_t", "Torque constant", "fixture.actuator.motor.torque_constant_nm_per_a",
              0.0758, 0.0476, 9.7024, "N·m/A"),
    Table2Row("J_m", "Rotor inertia", "fixture.actuator.motor.rotor_inertia_kg_m2",
              6.52e-6, 1.26e-6, 19.4e-6, "kg·m²"),
    Table2Row("c", "Joint stiffness", "fixture.actuator.stiffness_nm_per_rad",
              200.0, 139.0, 25600.0, "N·m/rad"),
    Table2Row("J_l", "Joint inertia", "fixture.link_inertia_kg_m2",
              0.3, 0.234, 0.398, "kg·m²"),
    Table2Row("T_sc", "Sensor-controller delay", "bus.sensor_delay_s",
              0.002, 0.0, 0.0028, "s"),
    Table2Row("T_ca", "Controller-actuator delay", "bus.actuator_delay_s",
              0.004, 0.0, 0.512, "s"),
    Table2Row("C_t", "Global Coulomb friction", "fixture.actuator.friction.coulomb_nm",
              0.0203, 0.0010, 0.651, "N·m"),
    Table2Row("dC_t", "Difference of Coulomb friction",
              "fixture.actuator.friction.coulomb_asymmetry_nm", -0.0025, -0.0324, 0.0, "N·m"),
    Table2Row("f_t", "Global viscous friction", "fixture.actuator.friction.viscous_nm_s_per_rad",
              6.5e-3, 0.0, 6.5e-3, "N·m·s/rad"),
    Table2Row("A_u", "Input amplitude", "signal.reference_amplitude_rad", 1.0, 0.0, 128.0, "rad"),
    Table2Row("f_u", "Input frequency", "signal.reference_frequency_hz", 5.0, 0.0, 640.0, "Hz"),
    Table2Row("A_d", "Disturbance amplitude", "signal.load_amplitude_nm", 25.0, 0.0, 3200.0, "N·m"),
    Table2Row("f_d", "Disturbance frequency", "signal.load_frequency_hz", 15.0, 0.0, 1920.0, "Hz"),
)
"""All sixteen rows, in the paper's order; the first twelve are physical parameters."""


def table2_row(symbol: str) -> Table2Row:
    """The row for ``symbol``; raises :class:`~rh2_sim.errors.ConfigError` if unknown."""
    from rh2_sim.errors import ConfigError, did_you_mean

    for row in TABLE2:
        if row.symbol == symbol:
            return row
    names = [r.symbol for r in TABLE2]
    raise ConfigError(
        f"unknown Table 2 parameter {symbol!r}{did_you_mean(symbol, names)}; "
        f"choose one of: {', '.join(names)}"
    )
