"""Actuator data of every registered robot: loading, validation naming the bad field,
sizing margins; Talos's: the URDF's torque limits, speeds above the URDF's, and gravity
torques of its walk within every joint's continuous torque."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import pytest

from rh2_sim.errors import ConfigError, ParameterError
from rh2_sim.params import ActuatorParams
from rh2_sim.robot import ACTUATORS_PATH, load_actuators, robot_entry, size_actuators
from rh2_sim.robot.talos import talos_joint_name
from rh2_sim.robot.talos_source import talos_source

GEAR_RATIO_RANGE = {"rh2": None, "talos": (100.0, 160.0)}
"""Per robot: the range its gear ratios keep to (``None``: not a rule of its data)."""
SPEED_MARGIN = 1.1
"""Talos: no-load speed over Talos's URDF velocity limit (actuators.toml's sizing rule)."""


def test_every_joint_has_validated_params(robot):
    actuators = load_actuators(robot.actuators_path)
    assert tuple(actuators) == robot.joint_names
    ratios = GEAR_RATIO_RANGE[robot.name]
    for a in actuators.values():
        assert isinstance(a.params, ActuatorParams)
        assert a.params.stiffness_nm_per_rad >= 1e4  # structural, not the paper's 200
        assert a.params.motor.torque_constant_nm_per_a == a.params.motor.back_emf_v_s_per_rad
        if ratios is not None:
            assert ratios[0] <= a.params.gear.ratio <= ratios[1]


def _write(tmp_path, old: str, new: str):
    text = ACTUATORS_PATH.read_text()
    assert old in text
    path = tmp_path / "actuators.toml"
    path.write_text(text.replace(old, new, 1))
    return path


def test_bad_value_names_the_field(tmp_path):
    path = _write(tmp_path, "gear_ratio = 240.0", "gear_ratio = -240.0")
    with pytest.raises(ParameterError, match=r"joint\.knee.*gear\.ratio"):
        load_actuators(path)


def test_bad_motor_value_names_the_motor(tmp_path):
    path = _write(tmp_path, "resistance_ohm = 1.16", "resistance_ohm = 0.0")
    with pytest.raises(ParameterError, match=r"motor\.re40_48v.*resistance_ohm"):
        load_actuators(path)


def test_unknown_key_suggests_the_right_one(tmp_path):
    path = _write(tmp_path, "stiffness_nm_per_rad = 3.0e4", "stifness_nm_per_rad = 3.0e4")
    with pytest.raises(ConfigError, match="did you mean 'stiffness_nm_per_rad'"):
        load_actuators(path)


def test_unknown_motor_is_reported(tmp_path):
    path = _write(tmp_path, 'motor = "re50_48v"', 'motor = "re60"')
    with pytest.raises(ConfigError, match="re60"):
        load_actuators(path)


def test_sizing_at_the_walk_stance_is_within_peak():
    from rh2_sim.planning.robot_gaits import walk_stance

    for s in size_actuators(load_actuators(), walk_stance("rh2")):
        assert s.peak_margin > 0.1, s  # at least 10 % headroom above gravity for dynamics


def test_sizing_sees_the_known_loads():
    from rh2_sim.planning.robot_gaits import planned_gait_torques, shipped_gaits, walk_stance

    acyclic = [p for p in shipped_gaits("rh2") if p.stem == "acyclic_step"]
    gait = planned_gait_torques(acyclic[0])
    sizing = {s.joint: s for s in size_actuators(load_actuators(), walk_stance("rh2"),
                                                  gaits=(gait,))}
    # standing: the knees carry the crouch; single support on the right leg: its hip roll
    # carries the body sideways and its knee the whole weight
    assert sizing["left_knee"].stance_nm > 10.0
    assert sizing["right_hip_roll"].gait_peak_nm[0] > 10.0 * sizing["right_hip_roll"].stance_nm
    assert sizing["right_knee"].gait_peak_nm[0] > sizing["left_knee"].gait_peak_nm[0]


# -- Talos only: its ratings are Talos's URDF ones --

@pytest.fixture(scope="module")
def talos_actuators():
    return load_actuators(robot_entry("talos").actuators_path)


@pytest.fixture(scope="module")
def talos_limits():
    root = ET.parse(talos_source().urdf_path).getroot()
    out = {}
    for j in root.findall("joint"):
        limit = j.find("limit")
        if limit is not None:
            out[j.get("name")] = (float(limit.get("effort")), float(limit.get("velocity")))
    return out


def test_limits_are_talos_urdf_ones(talos_actuators, talos_limits):
    for name, a in talos_actuators.items():
        effort, velocity = talos_limits[talos_joint_name(name)]
        assert a.peak_torque_nm == effort
        assert a.params.torque_limit_nm == effort
        assert a.no_load_speed_rad_s >= SPEED_MARGIN * velocity


def test_generated_urdf_limits(talos_limits):
    root = ET.parse(robot_entry("talos").urdf_path).getroot()
    for j in root.findall("joint"):
        if j.get("type") != "revolute":
            continue
        effort, velocity = talos_limits[talos_joint_name(j.get("name"))]
        limit = j.find("limit")
        assert float(limit.get("effort")) == effort
        assert float(limit.get("velocity")) == velocity


def test_talos_walk_torques_within_continuous_torque(talos_actuators):
    from rh2_sim.planning.robot_gaits import planned_gait_torques, shipped_gaits, walk_stance

    talos = robot_entry("talos")
    gaits = tuple(planned_gait_torques(p) for p in shipped_gaits("talos"))
    sizing = size_actuators(talos_actuators, walk_stance("talos"),
                            model=talos.pinocchio_model(), gaits=gaits)
    for s in sizing:
        assert s.continuous_margin > 0.0, s
        assert s.peak_margin > 0.0, s
        for k in range(len(gaits)):
            assert s.rms_margin(k) > 0.0, s
    loads = {s.joint: s for s in sizing}
    # the joints this model loads most (numbers in models/talos/actuators.toml)
    assert loads["right_knee"].gait_peak_nm[0] > loads["right_knee"].stance_nm > 40.0
    assert loads["right_hip_roll"].gait_peak_nm[0] > 80.0


# -- backlash and load-dependent friction (issue 17) --
def test_optional_backlash_and_load_friction_keys(tmp_path):
    """Absent: 0 (today's joints); given: they reach the knee's ActuatorParams."""
    assert all(a.params.backlash_rad == 0.0 and a.params.friction.load_coefficient == 0.0
               for a in load_actuators().values())
    path = _write(tmp_path, "gear_ratio = 240.0",
                  "gear_ratio = 240.0\nbacklash_rad = 0.002\nload_friction_coefficient = 0.05")
    knee = load_actuators(path)["left_knee"].params
    assert knee.backlash_rad == 0.002 and knee.friction.load_coefficient == 0.05


@pytest.mark.parametrize("key,value", [("backlash_rad", "-0.002"), ("backlash_rad", "nan"),
                                       ("load_friction_coefficient", "-0.05"),
                                       ("load_friction_coefficient", "nan")])
def test_bad_backlash_or_load_friction_names_the_field(tmp_path, key, value):
    path = _write(tmp_path, "gear_ratio = 240.0", f"gear_ratio = 240.0\n{key} = {value}")
    field = "backlash_rad" if key == "backlash_rad" else "friction.load_coefficient"
    with pytest.raises(ParameterError, match=rf"joint\.knee.*{field}"):
        load_actuators(path)
