"""Property-based tests of the validators: random parameter sets and scenario files.

Every numeric field accepts exactly the values its documented range allows; anything else
raises :class:`ParameterError` on one line naming the field. Scenario loaders raise only
:class:`ConfigError` (never a bare ``TypeError``/``KeyError``), and what they accept
round-trips through the resolved TOML.
"""

from __future__ import annotations

import math
import tempfile
import tomllib
from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from rh2_sim.errors import ConfigError, ParameterError
from rh2_sim.params import (
    ActuatorParams,
    BusFaults,
    BusParams,
    DriveParams,
    FrictionParams,
    GearParams,
    JointFixtureParams,
    MotorParams,
    friction_bias_on_purpose,
)
from rh2_sim.planning import scenario_from_dict, scenario_to_toml
from rh2_sim.planning.scenario import FaultsSpec
from rh2_sim.studies.scenario import load_scenario as load_joint_scenario
from rh2_sim.studies.scenario import scenario_to_toml as joint_to_toml

POS, NONNEG = (0.0, math.inf, False), (0.0, math.inf, True)
"""(low, high, low included): > 0 and >= 0."""

SPEC = [
    (MotorParams, "resistance_ohm", POS),
    (MotorParams, "inductance_h", POS),
    (MotorParams, "torque_constant_nm_per_a", POS),
    (MotorParams, "back_emf_v_s_per_rad", POS),
    (MotorParams, "rotor_inertia_kg_m2", POS),
    (MotorParams, "supply_voltage_v", POS),
    (MotorParams, "modulation_limit", (1e-9, 1.0, True)),
    (MotorParams, "current_limit_a", NONNEG),
    (FrictionParams, "viscous_nm_s_per_rad", NONNEG),
    (ActuatorParams, "stiffness_nm_per_rad", POS),
    (ActuatorParams, "torque_limit_nm", NONNEG),
    (JointFixtureParams, "link_inertia_kg_m2", POS),
    (BusParams, "cycle_s", POS),
    (BusParams, "sensor_delay_s", NONNEG),
    (BusParams, "actuator_delay_s", NONNEG),
    (BusParams, "encoder_noise_rad", NONNEG),
    (BusFaults, "sensor_frame_loss", (0.0, 0.999, True)),
    (BusFaults, "command_frame_loss", (0.0, 0.999, True)),
    (BusFaults, "sensor_jitter_s", NONNEG),
    (FaultsSpec, "sensor_frame_loss", (0.0, 0.999, True)),
    (FaultsSpec, "sensor_jitter_s", NONNEG),
]
"""(class, field, allowed range) as documented on the field."""

ANY_VALUE = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.floats(min_value=-2.0, max_value=2.0),
    st.integers(min_value=-10, max_value=10),
    st.booleans(), st.none(), st.text(max_size=3), st.lists(st.floats(), max_size=2))


def _allowed(value, rng) -> bool:
    low, high, low_included = rng
    if isinstance(value, bool) or not isinstance(value, int | float):
        return False
    x = float(value)
    if not math.isfinite(x):
        return False
    return (x >= low if low_included else x > low) and x <= high


@settings(max_examples=400, deadline=None)
@given(case=st.sampled_from(SPEC), value=ANY_VALUE)
def test_a_field_accepts_exactly_its_documented_range(case, value):
    cls, field, rng = case
    with friction_bias_on_purpose():  # legal-but-suspicious values warn, by design
        try:
            cls(**{field: value})
        except ParameterError as exc:
            assert not _allowed(value, rng), f"{field} = {value!r} was refused: {exc}"
            msg = str(exc)
            assert field in msg and "\n" not in msg and "allowed" in msg
            return
    assert _allowed(value, rng), f"{cls.__name__}.{field} = {value!r} was accepted"


@settings(max_examples=200, deadline=None)
@given(values=st.fixed_dictionaries({}, optional={
    "sensor_frame_loss": ANY_VALUE, "command_frame_loss": ANY_VALUE,
    "sensor_jitter_s": ANY_VALUE,
    "encoder_outages_s": st.lists(st.lists(st.floats(-1, 2), max_size=3), max_size=3),
    "encoder_outage_joints": st.lists(st.integers(-2, 20), max_size=3)}))
def test_bus_faults_valid_or_one_line_parameter_error(values):
    try:
        f = BusFaults(**values)
    except ParameterError as exc:
        assert "\n" not in str(exc) and str(exc).startswith("faults.")
        return
    for start, dur in f.encoder_outages_s:
        assert start >= 0 and dur >= 0
    assert f.any == bool(f.sensor_frame_loss or f.command_frame_loss or f.sensor_jitter_s
                         or f.encoder_outages_s)
    assert all(j >= 0 for j in f.encoder_outage_joints)


def test_nested_params_reject_wrong_types():
    for cls, field in ((ActuatorParams, "motor"), (ActuatorParams, "gear"),
                       (ActuatorParams, "drive"), (JointFixtureParams, "actuator"),
                       (BusParams, "faults")):
        for bad in (None, 3, "x", GearParams() if field != "gear" else DriveParams()):
            try:
                cls(**{field: bad})
            except ParameterError as exc:
                assert field in str(exc)
            else:
                raise AssertionError(f"{cls.__name__}.{field} = {bad!r} accepted")


WALK_KEYS = {
    "step": ["stride_m", "lift_height_m", "swing_leg", "strid_m"],
    "timing": ["single_support_s", "planning_dt_s", "control_dt_s", "pre_rol_s"],
    "com": ["height_m", "zmp_margin_m"],
    "closed_loop": ["controller", "sensor_delay_s", "actuator_delay_s", "noise_seed"],
    "bus": ["cycle_s", "sensor_delay_s", "actuator_delay_s", "encoder_noise_rad", "faults"],
    "faults": ["sensor_frame_loss", "sensor_jitter_s", "encoder_outages_s",
               "encoder_outage_joints", "sensor_frame_los"],
    "stepp": ["stride_m"],
}


@st.composite
def walk_dicts(draw):
    data = {}
    for section in draw(st.lists(st.sampled_from(list(WALK_KEYS)), max_size=3, unique=True)):
        keys = draw(st.lists(st.sampled_from(WALK_KEYS[section]), max_size=3, unique=True))
        data[section] = {k: draw(ANY_VALUE) for k in keys}
    if draw(st.booleans()):
        data["name"] = draw(st.one_of(st.text(max_size=5), st.integers()))
    return data


@settings(max_examples=300, deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
@given(data=walk_dicts())
def test_walk_scenario_loader_raises_only_config_errors_and_round_trips(data):
    try:
        scenario = scenario_from_dict(data)
    except ConfigError as exc:
        assert "\n" not in str(exc)
        return
    again = scenario_from_dict(tomllib.loads(scenario_to_toml(scenario)))
    assert again == scenario


JOINT_KEYS = {
    "reference": ["amplitude_rad", "frequency_hz", "amplitud_rad"],
    "load": ["amplitude_nm", "frequency_hz"],
    "bus": ["cycle_s", "sensor_delay_s", "encoder_noise_rad"],
    "faults": ["sensor_frame_loss", "sensor_jitter_s", "command_frame_loss"],
    "run": ["duration_s", "pre_roll_s", "seed"],
}
TOML_VALUE = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True), st.integers(-5, 5), st.booleans(),
    st.sampled_from(['"x"', '"feasible"']))


def _toml(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return "nan" if math.isnan(v) else ("inf" if v == math.inf else
                                            "-inf" if v == -math.inf else repr(v))
    return str(v)


@settings(max_examples=150, deadline=None)
@given(tables=st.dictionaries(
    st.sampled_from(list(JOINT_KEYS)),
    st.dictionaries(st.sampled_from(sum(JOINT_KEYS.values(), [])), TOML_VALUE, max_size=3),
    max_size=3))
def test_joint_scenario_loader_raises_only_config_errors_and_round_trips(tables):
    text = "".join(f"[{s}]\n" + "".join(f"{k} = {_toml(v)}\n" for k, v in t.items())
                   for s, t in tables.items())
    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / "case.toml"
        path.write_text(text, encoding="utf-8")
        try:
            scenario = load_joint_scenario(path)
        except ConfigError as exc:
            assert "\n" not in str(exc)
            return
        path.write_text(joint_to_toml(scenario), encoding="utf-8")
        assert load_joint_scenario(path) == scenario
