"""Scenario files: the shipped ones load, bad ones fail with helpful messages."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from rh2_sim.errors import ConfigError, ParameterError
from rh2_sim.planning import load_scenario, scenario_to_toml
from rh2_sim.robot.paths import URDF_PATH

GAITS = Path(__file__).resolve().parents[2] / "gaits"
PAPER = GAITS / "acyclic_step.toml"


def write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "bad.toml"
    path.write_text(text, encoding="utf-8")
    return path


def test_paper_step_values():
    s = load_scenario(PAPER)
    assert (s.step.stride_m, s.step.lift_height_m, s.step.swing_leg) == (0.20, 0.04, "left")
    assert (s.timing.double_support_s, s.timing.single_support_s) == (0.4, 0.5)
    assert s.timing.touchdown_s - s.timing.pre_roll_s == pytest.approx(0.9)
    assert s.timing.planning_dt_s == 0.01 and s.timing.control_dt_s == 0.0024
    assert s.robot.urdf_path == URDF_PATH  # the shipped RH-2 (package:models/rh2/rh2.urdf)
    assert s.closed_loop.controller == "ipid"


@pytest.mark.parametrize("name", ["acyclic_step", "short_step_right", "high_step_left"])
def test_resolved_toml_round_trip(name, tmp_path):
    s = load_scenario(GAITS / f"{name}.toml")
    again = load_scenario(write(tmp_path, scenario_to_toml(s)))
    assert again == s


def test_unknown_key_names_valid_keys_and_suggests(tmp_path):
    with pytest.raises(ConfigError) as err:
        load_scenario(write(tmp_path, "[step]\nstrid_m = 0.2\n"))
    msg = str(err.value)
    assert "unknown key 'strid_m' in [step]" in msg
    assert "valid keys: stride_m, lift_height_m, swing_leg" in msg
    assert "did you mean 'stride_m'?" in msg


def test_unknown_section_suggests(tmp_path):
    with pytest.raises(ConfigError, match=re.escape("did you mean 'timing'?")):
        load_scenario(write(tmp_path, "[timng]\npre_roll_s = 0.1\n"))


def test_unknown_closed_loop_key(tmp_path):
    with pytest.raises(ConfigError, match="unknown key 'seed' in \\[closed_loop\\]"):
        load_scenario(write(tmp_path, "[closed_loop]\nseed = 3\n"))


@pytest.mark.parametrize(
    ("text", "field", "allowed"),
    [
        ("[step]\nlift_height_m = -0.01\n", "step.lift_height_m", "[0, 0.3]"),
        ("[step]\nswing_leg = 'middle'\n", "step.swing_leg", "one of left, right"),
        ("[step]\nstride_m = '20 cm'\n", "step.stride_m", "a real number"),
        ("[timing]\nsingle_support_s = 0.505\n", "timing.single_support_s", "whole multiple"),
        ("[timing]\ndouble_support_s = 0\n", "timing.double_support_s", "> 0"),
        ("[com]\nheight_m = 0.01\n", "com.height_m", "[0.1, 3]"),
        ("[closed_loop]\ncontroller = 'ipd'\n", "closed_loop.controller", "pid, hlpid"),
        ("[closed_loop]\nnoise_seed = 1.5\n", "closed_loop.noise_seed", "an integer"),
    ],
)
def test_bad_values_name_field_and_range(tmp_path, text, field, allowed):
    with pytest.raises(ParameterError) as err:
        load_scenario(write(tmp_path, text))
    assert err.value.field == field
    assert allowed in str(err.value)


def test_missing_file_and_bad_toml(tmp_path):
    with pytest.raises(ConfigError, match="cannot read scenario file"):
        load_scenario(tmp_path / "nope.toml")
    with pytest.raises(ConfigError, match="not valid TOML"):
        load_scenario(write(tmp_path, "[step\n"))


def test_missing_urdf_and_bad_frame(tmp_path):
    from rh2_sim.planning import HumanoidModel, RobotSpec

    with pytest.raises(ConfigError, match="no URDF file"):
        HumanoidModel(RobotSpec(urdf_path=tmp_path / "x.urdf"))
    urdf = Path(__file__).with_name("biped_test.urdf")
    with pytest.raises(ConfigError, match="did you mean 'left_sole'"):
        HumanoidModel(RobotSpec(urdf_path=urdf, left_sole_frame="left_soul"))
