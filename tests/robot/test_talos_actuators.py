"""Talos's actuator data: the URDF's torque limits, speeds above the URDF's, and gravity
torques standing and in single support within every joint's continuous torque."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import pytest

from rh2_sim.robot import JOINT_NAMES, load_actuators, size_actuators
from rh2_sim.robot.talos import talos_joint_name
from rh2_sim.robot.talos_generate import TALOS_ACTUATORS_PATH, TALOS_URDF_PATH
from rh2_sim.robot.talos_source import talos_source
from rh2_sim.robot.talos_stances import talos_pinocchio_model

SPEED_MARGIN = 1.1
"""No-load speed over Talos's URDF velocity limit (actuators.toml's sizing rule)."""


@pytest.fixture(scope="module")
def actuators():
    return load_actuators(TALOS_ACTUATORS_PATH)


@pytest.fixture(scope="module")
def talos_limits():
    root = ET.parse(talos_source().urdf_path).getroot()
    out = {}
    for j in root.findall("joint"):
        limit = j.find("limit")
        if limit is not None:
            out[j.get("name")] = (float(limit.get("effort")), float(limit.get("velocity")))
    return out


def test_loader_reads_every_joint(actuators):
    assert tuple(actuators) == JOINT_NAMES
    for a in actuators.values():
        assert 100.0 <= a.params.gear.ratio <= 160.0


def test_limits_are_talos_urdf_ones(actuators, talos_limits):
    for name, a in actuators.items():
        effort, velocity = talos_limits[talos_joint_name(name)]
        assert a.peak_torque_nm == effort
        assert a.params.torque_limit_nm == effort
        assert a.no_load_speed_rad_s >= SPEED_MARGIN * velocity


def test_generated_urdf_limits(actuators, talos_limits):
    root = ET.parse(TALOS_URDF_PATH).getroot()
    for j in root.findall("joint"):
        if j.get("type") != "revolute":
            continue
        effort, velocity = talos_limits[talos_joint_name(j.get("name"))]
        limit = j.find("limit")
        assert float(limit.get("effort")) == effort
        assert float(limit.get("velocity")) == velocity


def test_walk_torques_within_continuous_torque(actuators):
    from rh2_sim.planning.robot_gaits import planned_gait_torques, shipped_gaits, walk_stance

    gaits = tuple(planned_gait_torques(p) for p in shipped_gaits("talos"))
    sizing = size_actuators(actuators, walk_stance("talos"), model=talos_pinocchio_model(),
                            gaits=gaits)
    for s in sizing:
        assert s.continuous_margin > 0.0, s
        assert s.peak_margin > 0.0, s
        for k in range(len(gaits)):
            assert s.rms_margin(k) > 0.0, s
    loads = {s.joint: s for s in sizing}
    # the joints this model loads most (numbers in models/talos/actuators.toml)
    assert loads["right_knee"].gait_peak_nm[0] > loads["right_knee"].stance_nm > 40.0
    assert loads["right_hip_roll"].gait_peak_nm[0] > 80.0
