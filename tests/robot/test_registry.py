"""The robot registry: a robot is a folder ``models/<name>/`` and one entry, every path
derives from the name, a scenario names its robot, and the walk simulates the named robot
only (any URDF plans)."""

from __future__ import annotations

import dataclasses
import shutil

import pytest

from rh2_sim.cli import main
from rh2_sim.errors import ConfigError, ParameterError
from rh2_sim.planning import RobotSpec, Scenario, load_scenario
from rh2_sim.resources import GAITS_DIR, robot_models_dir
from rh2_sim.robot import DEFAULT_ROBOT, ROBOT_NAMES, ROBOTS, robot_entry
from rh2_sim.walk import WalkConfig


def test_unknown_robot_is_refused(capsys):
    with pytest.raises(SystemExit) as exc:  # argparse: invalid choice
        main(["model", "--robot", "talo", "--check"])
    assert exc.value.code == 2
    assert "invalid choice: 'talo'" in capsys.readouterr().err
    with pytest.raises(ConfigError, match=r"unknown robot 'talo' \(did you mean 'talos'\?\)"):
        robot_entry("talo")
    with pytest.raises(ParameterError, match=r"robot.name = 'talo' is invalid; allowed: a "
                                             r"registered robot: rh2, talos \(did you mean"):
        RobotSpec(name="talo")


def test_every_path_derives_from_the_name(robot):
    assert ROBOTS[robot.name] is robot and robot.name in ROBOT_NAMES
    folder = robot_models_dir(robot.name)
    assert robot.folder == folder
    assert robot.urdf_path == folder / f"{robot.name}.urdf"
    assert robot.mjcf_path == folder / f"{robot.name}.xml"
    assert (robot.scene_path, robot.actuators_path, robot.gains_path) == (
        folder / "scene.xml", folder / "actuators.toml", folder / "gains.toml")
    for path in (robot.urdf_path, robot.mjcf_path, robot.scene_path, robot.actuators_path,
                 robot.gains_path, folder / "README.md"):
        assert path.is_file(), path
    assert (GAITS_DIR / f"{robot.walk_gait}.toml").is_file()
    assert robot.joint_names == robot.description().joint_names


def test_a_scenario_names_its_robot(robot):
    spec = RobotSpec(name=robot.name)
    assert spec.urdf_path == robot.urdf_path
    assert spec.joint_names == robot.joint_names
    assert RobotSpec().name == DEFAULT_ROBOT
    assert Scenario().to_dict()["robot"]["name"] == DEFAULT_ROBOT


def test_shipped_gaits_name_their_robot():
    names = {}
    for path in sorted(GAITS_DIR.glob("*.toml")):
        spec = load_scenario(path).robot
        assert spec.urdf_path == robot_entry(spec.name).urdf_path, path
        names[path.stem] = spec.name
    assert names["acyclic_step"] == "rh2" and names["talos_step"] == "talos"


def test_walk_needs_the_named_robots_urdf(tmp_path):
    """The walk simulates ``robot.name``'s MJCF: a URDF of another robot is refused (the
    original code silently walked Talos here), a byte-identical copy is accepted."""
    scenario = load_scenario(GAITS_DIR / "acyclic_step.toml")
    talos_urdf = robot_entry("talos").urdf_path
    other = dataclasses.replace(scenario, robot=dataclasses.replace(
        scenario.robot, urdf_path=talos_urdf))
    with pytest.raises(ParameterError, match=r"robot.urdf_path = .*talos.urdf.* robot "
                                             r"'rh2''s generated URDF"):
        WalkConfig(scenario=other)
    copy = tmp_path / "copy.urdf"
    shutil.copyfile(robot_entry("rh2").urdf_path, copy)
    same = dataclasses.replace(scenario, robot=dataclasses.replace(scenario.robot,
                                                                   urdf_path=copy))
    assert WalkConfig(scenario=same).robot == "rh2"


def test_extending_lists_the_files_and_fields_of_a_robot(robot):
    """docs/extending.md, *Add a robot*: every file it names exists for each registered
    robot (``<name>`` and ``<walk_gait>`` filled in), and it names every field of
    :class:`RobotEntry`."""
    import re
    from dataclasses import fields
    from pathlib import Path

    repo = Path(__file__).resolve().parents[2]
    text = (repo / "docs" / "extending.md").read_text()
    section = text.split("## Add a robot", 1)[1].split("\n## ", 1)[0]
    rows = re.findall(r"^\| `([^`]+)` \|", section, re.MULTILINE)
    assert rows, "no file table in the section"
    for row in rows:
        path = row.replace("<name>", robot.name).replace("<walk_gait>", robot.walk_gait)
        matches = sorted(repo.glob(path))
        assert matches, f"docs/extending.md names {row}: nothing at {path}"
    for field in fields(type(robot)):
        assert f"`{field.name}`" in section, field.name
