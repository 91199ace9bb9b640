"""The configuration layer (rh2_sim.config): strict dataclass tables, one schema rule, one
writer; the walk scenario's [bus] table."""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

import pytest

from rh2_sim.config import SCHEMA, dump_toml, from_dict, load_toml, to_dict
from rh2_sim.errors import ConfigError, ParameterError
from rh2_sim.params import BusFaults, BusParams
from rh2_sim.planning import load_scenario, scenario_to_toml
from rh2_sim.studies.scenario import load_scenario as load_joint_scenario


@dataclass(frozen=True)
class Inner:
    gain: float = 1.0
    names: tuple[str, ...] = ()


@dataclass(frozen=True)
class Outer:
    count: int
    inner: Inner = field(default_factory=Inner)
    windows: tuple[tuple[float, float], ...] = ()


def test_from_dict_builds_nested_frozen_dataclasses_with_tuples():
    got = from_dict(Outer, {"count": 2, "inner": {"gain": 3, "names": ["a", "b"]},
                            "windows": [[0.5, 1.0]]})
    assert got == Outer(2, Inner(3, ("a", "b")), ((0.5, 1.0),))
    assert from_dict(Outer, to_dict(got)) == got


def test_unknown_key_names_the_table_the_valid_keys_and_the_closest():
    with pytest.raises(ConfigError, match=r"unknown key 'gian' in \[inner\]; valid keys: "
                                          r"gain, names \(did you mean 'gain'\?\)"):
        from_dict(Outer, {"count": 1, "inner": {"gian": 2.0}})


@pytest.mark.parametrize("data, field_, allowed", [
    ({"count": 1.5}, "count", "an integer"),
    ({"count": True}, "count", "an integer"),
    ({"count": 1, "inner": {"gain": "x"}}, "inner.gain", "a real number"),
    ({"count": 1, "inner": {"names": [1]}}, "inner.names", "a list of strings"),
    ({"count": 1, "windows": [[1.0]]}, "windows", "a list of [real number, real number] pairs"),
])
def test_wrong_type_names_section_dot_key(data, field_, allowed):
    with pytest.raises(ParameterError) as err:
        from_dict(Outer, data)
    assert err.value.field == field_ and err.value.allowed == allowed


def test_missing_required_key_and_non_table():
    with pytest.raises(ConfigError, match="missing key 'count'"):
        from_dict(Outer, {})
    with pytest.raises(ConfigError, match=r"\[inner\] must be a table, got 3"):
        from_dict(Outer, {"count": 1, "inner": 3})


def test_dump_toml_round_trips_every_float_and_writes_the_schema():
    data = {"a": 0.1 + 0.2, "b": math.inf, "c": 5e-05, "t": {"s": "é\x7f\"", "w": [[1.0, 2.0]]}}
    text = dump_toml(data, "made by a test\nsecond line")
    assert text.startswith("# made by a test\n# second line\nschema = 1\n")
    assert tomllib.loads(text) == {"schema": SCHEMA, **data}


@pytest.mark.parametrize("load, text", [
    (load_scenario, "schema = 2\n"),
    (load_joint_scenario, "schema = 2\n"),
    (load_scenario, "schema = \"1\"\n"),
])
def test_one_schema_rule_for_every_scenario(load, text, tmp_path):
    path = tmp_path / "s.toml"
    path.write_text(text)
    with pytest.raises(ConfigError, match=r"schema = .* is invalid; allowed: 1"):
        load(path)
    path.write_text("schema = 1\n")
    load(path)  # the current version, written explicitly


def test_load_toml_one_line_errors(tmp_path):
    with pytest.raises(ConfigError, match="cannot read scenario file .*none.toml"):
        load_toml(tmp_path / "none.toml", "scenario file")
    with pytest.raises(ConfigError, match="cannot read gains file .*: not found"):
        load_toml(tmp_path / "none.toml", "gains file", binary_message=True)
    (tmp_path / "b.toml").write_bytes(b"a = \"\xff\"\n")
    with pytest.raises(ConfigError, match=r"is not UTF-8 text \(byte 0xff at offset 5\)"):
        load_toml(tmp_path / "b.toml", "scenario file")


# -- the walk scenario's [bus] --

def _walk(tmp_path: Path, text: str):
    path = tmp_path / "walk.toml"
    path.write_text(text)
    return load_scenario(path)


def test_walk_bus_table_is_busparams_and_sets_the_control_clock(tmp_path):
    s = _walk(tmp_path, "[bus]\ncycle_s = 0.0012\nsensor_delay_s = 0.001\n"
                        "actuator_delay_s = 0.0024\nencoder_noise_rad = 0.0\n")
    assert s.bus == BusParams(cycle_s=0.0012, sensor_delay_s=0.001, actuator_delay_s=0.0024,
                              encoder_noise_rad=0.0)
    assert s.timing.control_dt_s == 0.0012  # the references are sampled on the bus cycle
    assert _walk(tmp_path, "").bus == BusParams()  # the paper's bus by default


@pytest.mark.parametrize("text, moved", [
    ("[closed_loop]\nsensor_delay_s = 0.002\n",
     "closed_loop.sensor_delay_s moved to [bus] sensor_delay_s"),
    ("[closed_loop]\nactuator_delay_s = 0.004\n",
     "closed_loop.actuator_delay_s moved to [bus] actuator_delay_s"),
    ("[timing]\ncontrol_dt_s = 0.0024\n", "timing.control_dt_s moved to [bus] cycle_s"),
    ("[bus.faults]\nsensor_frame_loss = 0.1\n", "bus.faults moved to the top-level [faults]"),
])
def test_old_walk_keys_are_refused_saying_where_they_moved(text, moved, tmp_path):
    with pytest.raises(ConfigError, match=moved.replace("[", r"\[").replace("]", r"\]")):
        _walk(tmp_path, text)


def test_walk_bus_is_checked_for_the_walk(tmp_path):
    with pytest.raises(ParameterError, match=r"bus.cycle_s = 0.5 is invalid"):
        _walk(tmp_path, "[bus]\ncycle_s = 0.5\n")
    with pytest.raises(ConfigError, match="unknown key 'cycle' in \\[bus\\]"):
        _walk(tmp_path, "[bus]\ncycle = 0.5\n")


def test_walk_scenario_with_bus_and_faults_round_trips(tmp_path):
    s = _walk(tmp_path, "[bus]\ncycle_s = 0.0012\nencoder_noise_rad = 1e-4\n[faults]\n"
                        "encoder_outages_s = [[0.9, 0.05]]\n"
                        "encoder_outage_joints = [\"right_knee\"]\n")
    text = scenario_to_toml(s)
    assert "control_dt_s" not in text and "[bus]" in text
    again = tmp_path / "again.toml"
    again.write_text(text)
    assert load_scenario(again) == s


def test_walk_config_names_the_bus_keys():
    from dataclasses import replace

    from rh2_sim.walk import WalkConfig

    s = load_scenario("gaits/acyclic_step.toml")
    bad = replace(s, bus=replace(s.bus, sensor_delay_s=0.00213))
    with pytest.raises(ParameterError, match=r"^bus.sensor_delay_s = 0.00213"):
        WalkConfig(scenario=bad)
    assert BusFaults() == s.bus.faults


# -- gains files and tune's writer --

def test_tuned_gains_and_leg_gains_share_the_schema_rule(tmp_path):
    from rh2_sim.studies.gains import load_gains
    from rh2_sim.walk.gains import load_leg_gains

    path = tmp_path / "g.toml"
    path.write_text("schema = 1\n[ipid]\nalpha = 300.0\n")
    assert load_gains(path) == {"ipid": {"alpha": 300.0}}  # the one rule: schema = 1 is fine
    path.write_text("schema = 3\n[ipid]\nalpha = 300.0\n")
    for load in (load_gains, lambda p: load_leg_gains("ipid", p)):
        with pytest.raises(ConfigError, match="schema = 3 is invalid; allowed: 1"):
            load(path)


def test_merged_gains_file_is_written_by_the_one_writer_and_reads_back(tmp_path):
    from rh2_sim.studies.gains import load_gains, merge_gains_text

    text = merge_gains_text(None, {"meta": {"budget_s": math.inf, "scenario": "a\"b"},
                                   "ipid": {"alpha": 0.1 + 0.2}}, "header")
    assert text.startswith("# header\nschema = 1\n")
    path = tmp_path / "g.toml"
    path.write_text(text)
    assert load_gains(path) == {"ipid": {"alpha": 0.1 + 0.2}}
    assert tomllib.loads(text)["meta"] == {"budget_s": math.inf, "scenario": "a\"b"}


def test_identified_model_is_read_strictly(tmp_path):
    from rh2_sim.studies.gains import load_identified_model

    path = tmp_path / "m.toml"
    path.write_text("[model]\na1 = 1.0\na2 = 1.0\na3 = 1.0\ninput_delay_s = 0.0\nr_squre = 1\n")
    with pytest.raises(ConfigError, match=r"unknown key 'r_squre' in \[model\]"):
        load_identified_model(path)


# -- actuator data --

def _actuators(tmp_path: Path, old: str, new: str) -> Path:
    from rh2_sim.robot import ACTUATORS_PATH

    text = ACTUATORS_PATH.read_text()
    assert old in text
    path = tmp_path / "actuators.toml"
    path.write_text(text.replace(old, new, 1))
    return path


def test_actuator_data_wrong_type_names_the_table_and_key(tmp_path):
    from rh2_sim.robot import load_actuators

    path = _actuators(tmp_path, "gear_ratio = 240.0", "gear_ratio = \"240\"")
    with pytest.raises(ParameterError, match=r"joint\.knee\.gear_ratio = '240' is invalid; "
                                             r"allowed: a real number"):
        load_actuators(path)


def test_actuator_data_follows_the_one_schema_rule(tmp_path):
    from rh2_sim.robot import load_actuators

    with pytest.raises(ConfigError, match="schema = 2 is invalid; allowed: 1"):
        load_actuators(_actuators(tmp_path, "schema = 1", "schema = 2"))
    assert len(load_actuators(_actuators(tmp_path, "schema = 1", ""))) == 12  # optional


def test_actuator_drive_table_states_every_value(tmp_path):
    from rh2_sim.robot import load_actuators

    path = _actuators(tmp_path, "integral_ratio =", "integral_rati =")
    with pytest.raises(ConfigError, match=r"unknown key 'integral_rati' in \[drive\]"):
        load_actuators(path)
    path = _actuators(tmp_path, "integral_ratio = 0.1", "")
    with pytest.raises(ConfigError, match=r"\[drive\]: missing key 'integral_ratio'"):
        load_actuators(path)  # DriveParams has defaults, the data file must state them
