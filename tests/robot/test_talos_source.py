"""Talos's URDF and SRDF read strictly: a missing element or attribute is a ConfigError
naming it (not a TypeError or AttributeError from ``float(None)`` / ``None.split()``)."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from rh2_sim.errors import ConfigError
from rh2_sim.robot.talos_source import TalosSource, xml_value

_SRDF = """<robot name="talos">
  <group_state name="half_sitting" group="all">
    <joint name="root_joint" value="0 0 1.02 0 0 0 1"/>
    <joint name="leg_left_4_joint" {knee}/>
  </group_state>
  <specificities><feet><left><size {size}/></left></feet></specificities>
</robot>
"""


def _source(tmp_path: Path, knee: str = 'value="0.5"',
            size: str = 'width="0.2" height="0.1" depth="0.11"') -> TalosSource:
    srdf = tmp_path / "talos.srdf"
    srdf.write_text(_SRDF.format(knee=knee, size=size))
    return TalosSource("test", tmp_path / "talos.urdf", srdf)


def test_the_srdf_values_read(tmp_path):
    source = _source(tmp_path)
    assert dict(source.half_sitting_rad) == {"leg_left_4_joint": 0.5}
    assert source.half_sitting_root_height_m == pytest.approx(1.02)
    assert source.foot_size_m == (0.2, 0.1, 0.11)


def test_a_joint_without_its_value_is_named(tmp_path):
    with pytest.raises(ConfigError, match=r"leg_left_4_joint.*@value"):
        _ = _source(tmp_path, knee="").half_sitting_rad


def test_a_foot_without_its_depth_is_named(tmp_path):
    with pytest.raises(ConfigError, match=r"talos\.srdf.*<size.*@depth"):
        _ = _source(tmp_path, size='width="0.2" height="0.1"').foot_size_m


def test_xml_value_names_the_missing_child():
    joint = ET.fromstring('<joint name="leg_left_1_joint"><limit lower="-1"/></joint>')
    assert xml_value(joint, "limit", "lower", "x.urdf") == "-1"
    with pytest.raises(ConfigError, match=r"x\.urdf: <joint name='leg_left_1_joint'> "
                                          r"has no axis/@xyz"):
        xml_value(joint, "axis", "xyz", "x.urdf")
    with pytest.raises(ConfigError, match="has no limit/@upper"):
        xml_value(joint, "limit", "upper", "x.urdf")
