"""Actuator data: loading, validation naming the bad field, sizing margins."""

from __future__ import annotations

import pytest

from rh2_sim.errors import ConfigError, ParameterError
from rh2_sim.params import ActuatorParams
from rh2_sim.robot import ACTUATORS_PATH, JOINT_NAMES, load_actuators, size_actuators


def test_every_joint_has_validated_params():
    actuators = load_actuators()
    assert tuple(actuators) == JOINT_NAMES
    for a in actuators.values():
        assert isinstance(a.params, ActuatorParams)
        assert a.params.stiffness_nm_per_rad >= 1e4  # structural, not the paper's 200
        assert a.params.motor.torque_constant_nm_per_a == a.params.motor.back_emf_v_s_per_rad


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
