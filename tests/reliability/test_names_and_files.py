"""Scenario names stay one directory under runs/; paths, name lists and text files are
checked before any work (rh2_sim.user_inputs, rh2_sim.run_directory.default_run_dir)."""

from __future__ import annotations

import dataclasses
import re
from pathlib import Path

import pytest

from rh2_sim.errors import ConfigError, ParameterError
from rh2_sim.planning import Scenario
from rh2_sim.planning.scenario import RobotSpec
from rh2_sim.run_directory import default_run_dir
from rh2_sim.studies.scenario import JointScenario
from rh2_sim.user_inputs import (
    check_name_list,
    check_path_text,
    check_run_name,
    read_utf8_text,
)

GOOD = ["a", "acyclic_step", "high_step_left", "v1.2", "A-b_c", "x" * 64, "-x", "_"]
BAD = ["", ".", "..", ".hidden", "a/b", "/../../../../tmp/ESCAPED", "a\\b", "a b", "a\x00b",
       "a\nb", "x" * 65, "é", "a:b", 5, None]


@pytest.mark.parametrize("name", GOOD)
def test_safe_names_accepted_and_their_run_dir_is_one_level_under_runs(name):
    assert check_run_name("name", name) == name
    for command in ("plan", "walk", "joint"):
        out = default_run_dir(command, name)
        assert out.parent == Path("runs")
        assert re.fullmatch(rf"{command}-{re.escape(name)}-\d{{8}}-\d{{6}}", out.name)


@pytest.mark.parametrize("name", BAD)
def test_unsafe_names_rejected_by_both_scenarios(name):
    for build in (lambda: Scenario(name=name), lambda: JointScenario(name=name)):
        with pytest.raises(ParameterError) as err:
            build()
        assert err.value.field == "name"
        assert "\n" not in str(err.value)
        assert "1 to 64 characters of A-Z a-z 0-9 . _ -" in str(err.value)


def test_default_run_dir_refuses_a_name_that_leaves_runs():
    for name in ("a/b", "/../../tmp/x", "../x"):
        with pytest.raises(ConfigError, match="would leave runs/"):
            default_run_dir("plan", name)
    assert default_run_dir("domain").parent == Path("runs")


def test_path_text_refuses_control_characters_and_non_strings():
    assert check_path_text("f", "models/rh2/rh2.urdf") == Path("models/rh2/rh2.urdf")
    for bad in ("", "a\x00b", "a\nb", "a\tb", 5, ["a"]):
        with pytest.raises(ParameterError) as err:
            check_path_text("robot.urdf_path", bad)
        assert err.value.field == "robot.urdf_path"
    with pytest.raises(ParameterError):
        RobotSpec(urdf_path="rh2\x00.urdf")


def test_name_lists():
    assert check_name_list("f", ["a", "b"]) == ("a", "b")
    for bad in (5, "abc", [], [[1], [2]], ["a", ""], ["a", 3], None):
        with pytest.raises(ParameterError, match="a non-empty list of names"):
            check_name_list("robot.joint_names", bad)
    with pytest.raises(ParameterError, match="distinct names; repeated: a"):
        check_name_list("robot.joint_names", ["a", "b", "a"])
    with pytest.raises(ParameterError):
        dataclasses.replace(RobotSpec(), joint_names=5)


def test_read_utf8_text(tmp_path):
    good = tmp_path / "good.toml"
    good.write_text("name = \"café\"\n", encoding="utf-8")
    assert read_utf8_text(good, "scenario file") == "name = \"café\"\n"
    bad = tmp_path / "bad.toml"
    bad.write_bytes(b"name = \"caf\xe9\"\n")
    with pytest.raises(ConfigError, match=r"is not UTF-8 text \(byte 0xe9 at offset 11\)"):
        read_utf8_text(bad, "scenario file")
    with pytest.raises(ConfigError, match="cannot read scenario file"):
        read_utf8_text(tmp_path / "none.toml", "scenario file")
    with pytest.raises(ConfigError, match="cannot read scenario file"):
        read_utf8_text(tmp_path, "scenario file")  # a directory
