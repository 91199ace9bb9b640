"""Parameters: Table 2 defaults, validation messages, property-based validation."""

from __future__ import annotations

import math
import warnings
from dataclasses import replace

import pytest
from hypothesis import given
from hypothesis import strategies as st

from rh2_sim.errors import ConfigError, ParameterError
from rh2_sim.params import (
    TABLE2,
    BusParams,
    DriveParams,
    FrictionParams,
    GearParams,
    JointFixtureParams,
    MotorParams,
    friction_bias_on_purpose,
    table2_row,
)


def _get(root: dict, path: str) -> float:
    head, *rest = path.split(".")
    obj = root[head]
    for name in rest:
        obj = getattr(obj, name)
    return obj


def test_defaults_are_table2_nominal():
    roots = {"fixture": JointFixtureParams(), "bus": BusParams()}
    for row in TABLE2:
        if row.path.startswith("signal."):
            continue
        assert _get(roots, row.path) == row.nominal, row.symbol


def test_table2_rows_bracket_nominal():
    for row in TABLE2:
        assert row.lower <= row.nominal <= row.upper, row.symbol
    assert len(TABLE2) == 16


def test_unknown_table2_symbol_suggests():
    with pytest.raises(ConfigError, match="did you mean .R_m."):
        table2_row("R_n")


@pytest.mark.parametrize(
    ("factory", "field", "value", "allowed"),
    [
        (MotorParams, "resistance_ohm", 0.0, "> 0"),
        (MotorParams, "inductance_h", -1e-3, "> 0"),
        (MotorParams, "rotor_inertia_kg_m2", -6e-6, "> 0"),
        (MotorParams, "torque_constant_nm_per_a", math.nan, "finite"),
        (MotorParams, "modulation_limit", 0.0, "[1e-09, 1]"),
        (MotorParams, "modulation_limit", 1.5, "[1e-09, 1]"),
        (GearParams, "ratio", 0.0, "> 0"),
        (FrictionParams, "coulomb_nm", -0.1, ">= 0"),
        (FrictionParams, "viscous_side", "link", "joint, motor"),
        (BusParams, "sensor_delay_s", -0.001, ">= 0"),
        (BusParams, "cycle_s", 0.0, "> 0"),
        (BusParams, "encoder_noise_rad", math.inf, "finite"),
        (DriveParams, "natural_frequency_hz", -40.0, "> 0"),
        (JointFixtureParams, "link_inertia_kg_m2", 0.0, "> 0"),
    ],
)
def test_bad_value_names_field_value_and_range(factory, field, value, allowed):
    with pytest.raises(ParameterError) as info:
        factory(**{field: value})
    message = str(info.value)
    assert field in message
    assert repr(value) in message
    assert allowed in message


def test_wrong_type_is_rejected():
    with pytest.raises(ParameterError, match="a real number"):
        MotorParams(resistance_ohm="4.75")
    with pytest.raises(ParameterError, match="MotorParams"):
        replace(JointFixtureParams().actuator, motor=None)


def test_params_are_frozen():
    with pytest.raises(AttributeError):
        MotorParams().resistance_ohm = 1.0


def test_large_coulomb_asymmetry_warns():
    with pytest.warns(UserWarning, match="drives the joint"):
        FrictionParams(coulomb_nm=0.01, coulomb_asymmetry_nm=-0.02)


_positive = st.floats(min_value=1e-12, max_value=1e6, allow_nan=False)
_not_positive = st.one_of(st.floats(max_value=0.0), st.just(math.nan), st.just(math.inf))


@given(r=_positive, l_h=_positive, j=_positive, kt=_positive, kb=_positive)
def test_any_positive_motor_is_accepted(r, l_h, j, kt, kb):
    m = MotorParams(resistance_ohm=r, inductance_h=l_h, rotor_inertia_kg_m2=j,
                    torque_constant_nm_per_a=kt, back_emf_v_s_per_rad=kb)
    assert m.electrical_time_constant_s == pytest.approx(l_h / r)


@given(field=st.sampled_from(["resistance_ohm", "inductance_h", "rotor_inertia_kg_m2",
                              "supply_voltage_v"]), value=_not_positive)
def test_any_non_positive_motor_value_is_rejected(field, value):
    with pytest.raises(ParameterError, match=field):
        MotorParams(**{field: value})


@given(delay=st.floats(max_value=-1e-12), which=st.sampled_from(["sensor_delay_s",
                                                                 "actuator_delay_s"]))
def test_any_negative_delay_is_rejected(delay, which):
    with pytest.raises(ParameterError, match=which):
        BusParams(**{which: delay})


def test_friction_bias_on_purpose_drops_that_warning_only():
    with pytest.warns(UserWarning, match="something else") as record:
        with friction_bias_on_purpose():
            FrictionParams(coulomb_nm=0.01, coulomb_asymmetry_nm=-0.02)
            warnings.warn("something else", UserWarning, stacklevel=1)
    assert [str(w.message) for w in record] == ["something else"]
