"""[[disturbances]] and [plant] in a walk scenario: read, applied to the simulated model
only, refused when impossible (tests/walk/test_plant_errors.py)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from rh2_sim.config import loads_toml
from rh2_sim.errors import ConfigError, ParameterError
from rh2_sim.params import BusParams
from rh2_sim.params.disturbances import PlantErrors, Push
from rh2_sim.planning import Scenario
from rh2_sim.planning.scenario_loader import scenario_from_dict, scenario_to_toml
from rh2_sim.robot import load_actuators
from rh2_sim.robot.registry import robot_entry
from rh2_sim.walk import WalkConfig
from rh2_sim.walk.legs import PAYLOAD_BODY, _scale_model, build_leg_plant

ERRORS = PlantErrors(payload_kg=5.0, payload_offset_m=(0.03, 0.0, 0.1), floor_friction=0.6,
                     stiffness_scale=0.7, friction_scale=1.5)


def test_scenario_reads_and_writes_disturbances_and_plant():
    data = {"disturbances": [{"kind": "push", "body": "trunk", "start_s": 1.2,
                              "duration_s": 0.1, "force_n": [0.0, 60.0, 0.0]},
                             {"body": "left_shank", "start_s": 2.0, "duration_s": 0.05,
                              "force_n": [10.0, 0.0, 0.0]}],
            "plant": dataclasses.asdict(ERRORS)}
    sc = scenario_from_dict(data)
    assert sc.disturbances[0] == Push("trunk", 1.2, 0.1, (0.0, 60.0, 0.0))
    assert sc.disturbances[1].body == "left_shank" and sc.plant == ERRORS
    assert scenario_from_dict(loads_toml(scenario_to_toml(sc), "t")) == sc


@pytest.mark.parametrize("data, match", [
    ({"disturbances": [{"bdy": "trunk"}]}, "unknown key 'bdy'.*body"),
    ({"disturbances": {"body": "trunk"}}, r"array of tables"),
    ({"disturbances": [{"duration_s": -1.0}]}, r"disturbances\.duration_s"),
    ({"plant": {"payload_kgs": 1.0}}, "did you mean 'payload_kg'"),
    ({"plant": {"stiffness_scale": float("nan")}}, r"plant\.stiffness_scale"),
    ({"plant": {"payload_offset_m": [0.0, 0.1]}}, r"plant\.payload_offset_m"),
])
def test_bad_tables_are_refused(data, match):
    with pytest.raises((ConfigError, ParameterError), match=match):
        scenario_from_dict(data)


def test_plant_errors_change_the_simulated_model_only():
    nominal, wrong = build_leg_plant(BusParams()), build_leg_plant(BusParams(), errors=ERRORS)
    m0, m1 = nominal.model, wrong.model
    assert m1.body("trunk").subtreemass[0] == pytest.approx(
        m0.body("trunk").subtreemass[0] + 5.0, abs=1e-12)
    np.testing.assert_allclose(m1.body(PAYLOAD_BODY).pos, [0.03, 0.0, 0.1])
    assert m1.body(PAYLOAD_BODY).parentid[0] == m1.body("trunk").id
    np.testing.assert_allclose(m1.tendon_stiffness, 0.7 * m0.tendon_stiffness, rtol=1e-15)
    # the rotor dofs (the payload adds none): Coulomb and viscous friction × 1.5
    np.testing.assert_allclose(m1.dof_frictionloss, 1.5 * m0.dof_frictionloss, rtol=1e-15)
    np.testing.assert_allclose(m1.dof_damping, 1.5 * m0.dof_damping, rtol=1e-15)
    np.testing.assert_allclose(wrong.plant.coulomb_asymmetry_nm,
                               1.5 * nominal.plant.coulomb_asymmetry_nm, rtol=1e-15)
    for side in ("left", "right"):
        assert m1.geom_friction[m1.geom(f"{side}_sole").id, 0] == 0.6
    # the nominal ratings the controllers know stay
    np.testing.assert_array_equal(wrong.stiffness_nm_per_rad, nominal.stiffness_nm_per_rad)
    assert np.array_equal(wrong.plant.stiffness, 0.7 * nominal.plant.stiffness)


def test_nominal_errors_change_nothing_in_the_model():
    legs = build_leg_plant(BusParams())
    model = legs.model
    before = {name: np.array(getattr(model, name)) for name in
              ("geom_friction", "tendon_stiffness", "dof_frictionloss", "dof_damping",
               "body_mass")}
    _scale_model(model, {}, PlantErrors(),
                 [model.geom("left_sole").id, model.geom("right_sole").id])
    for name, value in before.items():
        assert np.array_equal(getattr(model, name), value), name


def test_a_payload_beyond_the_actuators_is_refused_naming_the_joint():
    with pytest.raises(ParameterError, match=r"plant\.payload_kg = 150.*joint left_hip_roll "
                                             r"needs .* above its peak torque"):
        WalkConfig(scenario=Scenario(plant=PlantErrors(payload_kg=150.0)))
    peak = load_actuators(robot_entry("rh2").actuators_path)["left_hip_roll"].peak_torque_nm
    assert peak < 302.7  # the torque the message names


def test_a_push_on_a_missing_body_lists_the_bodies():
    with pytest.raises(ParameterError, match="disturbances.body = 'head'.*trunk, "
                                             "left_hip_yaw_link"):
        WalkConfig(scenario=Scenario(disturbances=(Push(body="head"),)))


def test_a_walk_echoes_its_push_and_plant_errors_and_reports_the_measured_zmp(default_plan):
    from rh2_sim.walk import run_walk
    from rh2_sim.walk.metrics import summarize

    push = Push(body="trunk", start_s=1.55, duration_s=0.1, force_n=(0.0, 20.0, 0.0))
    errors = PlantErrors(payload_kg=2.0, stiffness_scale=0.9)
    pushed = Scenario(disturbances=(push,), plant=errors)
    result = run_walk(WalkConfig(scenario=pushed), default_plan(pushed))
    summary = summarize(result)
    echoed = summary["disturbances"][0]
    assert echoed["body"] == "trunk" and echoed["start_s"] == 1.55
    np.testing.assert_allclose(echoed["impulse_n_s"], [0.0, 2.0, 0.0])
    assert summary["plant"]["payload_kg"] == 2.0 and summary["plant"]["nominal"] is False
    zmp = summary["zmp"]
    assert zmp["single_support_ticks"] > 100
    assert 0.0 <= zmp["single_support_inside_fraction"] <= 1.0
    assert np.isfinite(zmp["min_margin_m"])
    # the push moved the robot sideways (+y) compared with the same plant unpushed
    unpushed = Scenario(plant=errors)
    still = run_walk(WalkConfig(scenario=unpushed), default_plan(unpushed), stop_s=1.75)
    k = np.searchsorted(result.time_s, 1.7)
    assert result.bodies.com_m[k, 1] > still.bodies.com_m[k, 1] + 1e-4
    np.testing.assert_array_equal(result.bodies.com_m[:k - 100], still.bodies.com_m[:k - 100])


# -- backlash and load-dependent friction (issue 17) --
def test_plant_backlash_and_load_friction_reach_every_drive():
    """[plant] backlash_rad widens every spring's dead band to ±b/2, load_friction_coefficient
    is added to every drive's μ (after friction_scale); the springs' torques honour the band."""
    legs = build_leg_plant(BusParams(), errors=PlantErrors(backlash_rad=2e-3,
                                                           load_friction_coefficient=0.05,
                                                           friction_scale=2.0))
    plant, model = legs.plant, legs.model
    assert np.allclose(model.tendon_lengthspring[plant.tendon], [-1e-3, 1e-3], atol=0.0)
    assert np.all(plant.load_friction_coefficient == 0.05)  # 2 x 0 (actuators.toml) + 0.05
    plant.reset()
    model_free = build_leg_plant(BusParams()).model
    assert np.array_equal(model.dof_frictionloss, model_free.dof_frictionloss * 2.0)
    assert np.all(plant.spring_torque_nm() == 0.0)  # relaxed springs: inside the play


def test_plant_encoder_counts_reach_every_joint_and_zero_keeps_the_actuator_file():
    """[plant] link/motor_encoder_counts_per_rev replace every joint's counts (Δ = 2π/n on
    every drive of the plant); 0 keeps the actuator file's (ideal today); the scenario
    reads and writes them."""
    legs = build_leg_plant(BusParams(), errors=PlantErrors(link_encoder_counts_per_rev=2**17,
                                                           motor_encoder_counts_per_rev=2000))
    plant = legs.plant
    assert np.array_equal(plant.link_encoder_step_rad, np.full((1, 12), 2 * np.pi / 2**17))
    assert np.array_equal(plant.motor_encoder_step_rad, np.full((1, 12), 2 * np.pi / 2000))
    only_motor = build_leg_plant(BusParams(),
                                 errors=PlantErrors(motor_encoder_counts_per_rev=500)).plant
    assert np.all(only_motor.link_encoder_step_rad == 0.0)
    assert np.allclose(only_motor.motor_encoder_step_rad, 2 * np.pi / 500, rtol=1e-15)
    sc = scenario_from_dict({"plant": {"link_encoder_counts_per_rev": 4096}})
    assert sc.plant.link_encoder_counts_per_rev == 4096 and not sc.plant.nominal
    assert scenario_from_dict(loads_toml(scenario_to_toml(sc), "t")) == sc
