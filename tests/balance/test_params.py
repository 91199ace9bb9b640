"""The [stabilizer] table: parsed, validated, written back; its switch by scenario kind."""

from __future__ import annotations

import pytest

from rh2_sim.errors import ConfigError, ParameterError
from rh2_sim.params.stabilizer import StabilizerParams
from rh2_sim.planning import scenario_from_dict
from rh2_sim.planning.scenario_loader import load_scenario, scenario_to_toml


def test_the_table_is_read_and_written_back(tmp_path):
    sc = scenario_from_dict({"stabilizer": {"enabled": True, "dcm_gain_per_s": 3.0}})
    assert sc.stabilizer == StabilizerParams(enabled=True, dcm_gain_per_s=3.0)
    path = tmp_path / "s.toml"
    path.write_text(scenario_to_toml(sc))
    assert load_scenario(path).stabilizer == sc.stabilizer
    assert "stabilizer" not in scenario_from_dict({}).to_dict()  # default: not written


def test_unknown_key_is_refused_with_did_you_mean():
    with pytest.raises(ConfigError, match="unknown key 'dcm_gain_per_second' in "
                                          r"\[stabilizer\].*dcm_gain_per_s"):
        scenario_from_dict({"stabilizer": {"dcm_gain_per_second": 1.0}})


@pytest.mark.parametrize("key, value", [("zmp_gain_per_s", -1.0), ("leak_time_s", 0.0),
                                        ("velocity_cutoff_hz", float("nan")),
                                        ("max_com_offset_m", 0.5), ("enabled", 1),
                                        ("dcm_integral_gain_per_s", -0.5),
                                        ("dcm_integral_gain_per_s", float("inf")),
                                        ("foot_force_gain_m_per_n_s", -1e-4),
                                        ("max_foot_height_difference_m", 0.1)])
def test_bad_values_name_the_field(key, value):
    with pytest.raises(ParameterError, match=f"stabilizer.{key}"):
        StabilizerParams(**{key: value})


def test_enabled_by_kind():
    assert StabilizerParams().enabled_for("walk") and StabilizerParams().enabled_for("footsteps")
    assert not StabilizerParams().enabled_for("step")
    assert StabilizerParams(enabled=True).enabled_for("step")
    assert not StabilizerParams(enabled=False).enabled_for("walk")
