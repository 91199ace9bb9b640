"""A scenario's URDF is checked before planning (rh2_sim.planning.urdf_check)."""

from __future__ import annotations

from pathlib import Path

import pytest

from rh2_sim.errors import ConfigError, ParameterError
from rh2_sim.planning import load_scenario
from rh2_sim.planning.scenario import RobotSpec
from rh2_sim.planning.urdf_check import validate_robot_urdf, validate_urdf_file

HERE = Path(__file__).resolve().parent
TEST_URDF = HERE / "biped_test.urdf"
RH2_URDF = HERE.parents[1] / "models" / "rh2" / "rh2.urdf"

ONE_LINK = '<?xml version="1.0"?>\n<robot name="one"><link name="trunk"/></robot>\n'


@pytest.mark.parametrize("urdf", [TEST_URDF, RH2_URDF])
def test_the_bipeds_pass(urdf):
    validate_robot_urdf(RobotSpec(urdf_path=urdf))


@pytest.mark.parametrize(
    ("content", "problem"),
    [
        (b"", "this file is empty"),
        (b"  \n", "this file is empty"),
        (b"just words\n", "this file is not XML"),
        (b"[robot]\nname = 'x'\n", "this file is not XML"),
        (b"<html><body>robot</body></html>", "its root element is <html>"),
        (b"<?xml version='1.0'?><robot name='x'><link name='a'>", "this file is not XML"),
        (ONE_LINK.encode(), "it lacks movable joints of robot.joint_names: left_hip_yaw"),
    ],
)
def test_wrong_files_name_the_field_the_value_and_what_is_allowed(tmp_path, content, problem):
    path = tmp_path / "robot.urdf"
    path.write_bytes(content)
    with pytest.raises(ParameterError) as err:
        validate_robot_urdf(RobotSpec(urdf_path=path))
    msg = str(err.value)
    assert err.value.field == "robot.urdf_path" and err.value.value == str(path)
    assert "allowed: a URDF file (UTF-8 XML whose root element is <robot>)" in msg
    assert problem in msg and "\n" not in msg


def test_binary_file(tmp_path):
    path = tmp_path / "robot.urdf"
    path.write_bytes(b"\x7fELF\x02\x01\x01\x00\xff\xfe")
    with pytest.raises(ConfigError, match=r"robot.urdf_path = .* is not UTF-8 text \(byte "
                                          r"0xff at offset 8\); allowed: a URDF file"):
        validate_robot_urdf(RobotSpec(urdf_path=path))


def test_missing_joint_suggests_and_missing_frame_names_its_field(tmp_path):
    spec = RobotSpec(urdf_path=TEST_URDF, joint_names=("left_knee", "left_kne"))
    with pytest.raises(ParameterError, match="left_kne \\(did you mean 'left_knee'\\?\\)"):
        validate_robot_urdf(spec)
    with pytest.raises(ConfigError, match="robot.trunk_frame: no frame 'trunc'.*did you mean "
                                          "'trunk'"):
        validate_robot_urdf(RobotSpec(urdf_path=TEST_URDF, trunk_frame="trunc"))
    text = TEST_URDF.read_text(encoding="utf-8").replace('"left_foot"', '"left_fot"')
    (tmp_path / "b.urdf").write_text(text, encoding="utf-8")
    with pytest.raises(ConfigError, match="placo's HumanoidRobot needs 'left_foot'"):
        validate_robot_urdf(RobotSpec(urdf_path=tmp_path / "b.urdf"))


def test_fixed_joints_do_not_count_as_planned_joints(tmp_path):
    text = TEST_URDF.read_text(encoding="utf-8")
    start = text.index('<joint name="left_knee"')
    end = text.index(">", start)
    head = text[start:end]
    assert 'type="revolute"' in head
    (tmp_path / "b.urdf").write_text(text[:start] + head.replace('type="revolute"',
                                                                 'type="fixed"')
                                     + text[end:], encoding="utf-8")
    with pytest.raises(ParameterError, match="lacks movable joints of robot.joint_names: "
                                             "left_knee \\('left_knee' is a fixed joint\\);"):
        validate_robot_urdf(RobotSpec(urdf_path=tmp_path / "b.urdf"))


def test_the_loader_checks_before_returning(tmp_path):
    (tmp_path / "one.urdf").write_text(ONE_LINK, encoding="utf-8")
    (tmp_path / "s.toml").write_text('[robot]\nurdf_path = "one.urdf"\n', encoding="utf-8")
    with pytest.raises(ParameterError, match="its movable joints: none"):
        load_scenario(tmp_path / "s.toml")


def test_no_file():
    with pytest.raises(ConfigError, match="robot.urdf_path: no URDF file at"):
        validate_urdf_file(HERE / "none.urdf")
