"""One robustness case: Table 2 values applied to the nominal joint, bus and signals.

A case is what a stability-domain probe or a Monte Carlo sample simulates: the plant
(:class:`~rh2_sim.params.JointFixtureParams`), the bus (:class:`~rh2_sim.params.BusParams`)
and the benchmark's reference θ_d = A_u sin(2π f_u t) and load τ_l = A_d sin(2π f_d t).
Values are set through the field path each :data:`~rh2_sim.params.TABLE2` row names.

Physical limits applied here (documented choices):

- delays T_sc, T_ca are rounded to the nearest whole physics step (0.1 ms by default), since
  the bus and MuJoCo's history buffers work in whole steps;
- K_b (and every other parameter that must be > 0) is floored at
  :data:`POSITIVE_FLOOR_FRACTION` × its nominal value.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from typing import Any

from rh2_sim.errors import ConfigError
from rh2_sim.params import TABLE2, BusParams, JointFixtureParams, table2_row
from rh2_sim.plant.fixture import DEFAULT_PHYSICS_STEP_S

__all__ = ["Case", "make_case", "PHYSICAL", "POSITIVE_FLOOR_FRACTION", "STRICTLY_POSITIVE",
           "SYMBOLS"]

POSITIVE_FLOOR_FRACTION = 1e-3
"""Parameters that must stay > 0 are floored at this fraction of their nominal value."""
STRICTLY_POSITIVE = ("R_m", "L_m", "K_b", "K_t", "J_m", "c", "J_l")
"""Table 2 symbols the plant requires > 0 (the others may be 0)."""
SYMBOLS = tuple(r.symbol for r in TABLE2)
"""All sixteen Table 2 symbols, in the paper's order."""
PHYSICAL = SYMBOLS[:12]
"""The twelve physical parameters (the plant's; the last four are the signals'), which a
stability domain searches and a Monte Carlo sample draws."""


@dataclass(frozen=True)
class Case:
    """Plant, bus and benchmark signals of one simulated joint."""

    fixture: JointFixtureParams = field(default_factory=JointFixtureParams)
    bus: BusParams = field(default_factory=BusParams)
    reference_amplitude_rad: float = 1.0
    """A_u [rad]."""
    reference_frequency_hz: float = 5.0
    """f_u [Hz]."""
    load_amplitude_nm: float = 25.0
    """A_d [N·m]."""
    load_frequency_hz: float = 15.0
    """f_d [Hz]."""

    def values(self) -> dict[str, float]:
        """The sixteen Table 2 values of this case (SI units), by symbol."""
        return {r.symbol: float(_get(self, r.path)) for r in TABLE2}


def _get(case: Case, path: str) -> float:
    root, *rest = path.split(".")
    if root == "signal":
        return getattr(case, rest[0])
    obj: Any = case.fixture if root == "fixture" else case.bus
    for name in rest:
        obj = getattr(obj, name)
    return obj


def _set(obj, names: list[str], value: float):
    if len(names) == 1:
        return replace(obj, **{names[0]: value})
    child = getattr(obj, names[0])
    return replace(obj, **{names[0]: _set(child, names[1:], value)})


def physical_value(symbol: str, value: float,
                   physics_step_s: float = DEFAULT_PHYSICS_STEP_S) -> float:
    """``value`` after the limits of the module docstring (delay rounding, > 0 floor)."""
    row = table2_row(symbol)
    if row.path.startswith("bus.") and row.path.endswith("delay_s"):
        return round(max(value, 0.0) / physics_step_s) * physics_step_s
    if symbol in STRICTLY_POSITIVE:
        return max(value, POSITIVE_FLOOR_FRACTION * row.nominal)
    return value


def make_case(values: Mapping[str, float], base: Case | None = None,
              physics_step_s: float = DEFAULT_PHYSICS_STEP_S) -> Case:
    """``base`` (default: Table 2 nominal, the benchmark's bus) with ``values`` applied.

    ``values`` maps Table 2 symbols to SI values; each goes through :func:`physical_value`.
    """
    case = Case() if base is None else base
    fixture, bus, signal = case.fixture, case.bus, {}
    for symbol, value in values.items():
        if symbol not in SYMBOLS:
            table2_row(symbol)  # raises ConfigError naming the valid symbols
        v = physical_value(symbol, float(value), physics_step_s)
        root, *rest = table2_row(symbol).path.split(".")
        if root == "fixture":
            fixture = _set(fixture, rest, v)
        elif root == "bus":
            bus = _set(bus, rest, v)
        elif root == "signal":
            signal[rest[0]] = v
        else:  # pragma: no cover - TABLE2 is package data
            raise ConfigError(f"Table 2 row {symbol!r} has an unknown path root {root!r}")
    return replace(case, fixture=fixture, bus=bus, **signal)
