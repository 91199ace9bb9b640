"""The Menagerie-style MuJoCo files of each robot: ``scene.xml`` including ``<robot>.xml``,
default classes, the ``stand`` keyframe at the walk's initial stance, the IMU and ankle
force/torque sensors, and ``README.md``."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import mujoco
import numpy as np
import pytest

from rh2_sim.params import BusParams
from rh2_sim.robot import FLOOR_NAME
from rh2_sim.robot.mjcf import IMU_SITE
from rh2_sim.robot.model_files import README_FILE, SCENE_FILE, STAND_KEY
from rh2_sim.walk.legs import DEFAULT_SINK_M, build_leg_plant

SENSORS = {"imu_orientation": ("framequat", IMU_SITE), "imu_gyro": ("gyro", IMU_SITE),
           "imu_accelerometer": ("accelerometer", IMU_SITE),
           "left_ankle_force": ("force", "left_ankle"),
           "left_ankle_torque": ("torque", "left_ankle"),
           "right_ankle_force": ("force", "right_ankle"),
           "right_ankle_torque": ("torque", "right_ankle")}
TYPES = {"framequat": mujoco.mjtSensor.mjSENS_FRAMEQUAT, "gyro": mujoco.mjtSensor.mjSENS_GYRO,
         "accelerometer": mujoco.mjtSensor.mjSENS_ACCELEROMETER,
         "force": mujoco.mjtSensor.mjSENS_FORCE, "torque": mujoco.mjtSensor.mjSENS_TORQUE}


@pytest.fixture(scope="module")
def scene(robot):
    """Each registered robot (``robot``, tests/robot/conftest.py) and its scene."""
    path = robot.mjcf_path.parent / SCENE_FILE
    assert path == robot.scene_path
    return robot.name, robot, path, mujoco.MjModel.from_xml_path(str(path))


def _arrays(model: mujoco.MjModel) -> dict[str, np.ndarray]:
    out = {}
    for k in dir(model):
        if k.startswith(("_", "name", "key")):
            continue
        value = getattr(model, k)
        if isinstance(value, np.ndarray):
            out[k] = value
    return out


def test_scene_includes_the_robot_alone(scene):
    name, robot, path, model = scene
    root = ET.parse(path).getroot()
    assert [e.get("file") for e in root.iter("include")] == [robot.mjcf_path.name]
    robot_root = ET.parse(robot.mjcf_path).getroot()
    assert robot_root.get("model") == name
    assert FLOOR_NAME not in {g.get("name") for g in robot_root.iter("geom")}
    assert not list(robot_root.iter("light"))
    assert model.geom(FLOOR_NAME).type == mujoco.mjtGeom.mjGEOM_PLANE
    assert model.nlight == 1


def test_scene_is_the_walks_model(scene):
    """The scene compiles to the very model the walk builds in memory (default bus)."""
    name, _, _, model = scene
    walk = build_leg_plant(BusParams(), robot=name).model
    a, b = _arrays(walk), _arrays(model)
    assert a.keys() == b.keys()
    for k in a:
        np.testing.assert_array_equal(a[k], b[k], err_msg=k)


def test_default_classes_are_used(scene):
    name, robot, _, _ = scene
    root = ET.parse(robot.mjcf_path).getroot()
    top = root.find("default/default")
    assert top.get("class") == name
    assert {d.get("class") for d in top.findall("default")} == {"visual", "sole", "frame"}
    geoms = list(root.find("worldbody").iter("geom"))
    soles = [g for g in geoms if g.get("name") in ("left_sole", "right_sole")]
    assert [g.get("class") for g in soles] == ["sole", "sole"]
    assert all(g.get("class") == "visual" for g in geoms if "_visual" in (g.get("name") or ""))
    sites = list(root.find("worldbody").iter("site"))
    assert sites and all(s.get("class") == "frame" for s in sites)


def test_stand_keyframe_is_the_walks_initial_pose(scene, walk_gait_plan):
    name, _, _, model = scene
    plan = walk_gait_plan(name)[1]  # plan_gait(walk_scenario(name)), shared
    legs = build_leg_plant(BusParams(), robot=name)
    cols = [plan.joint_names.index(n) for n in legs.joint_names]
    walk_qpos = legs.qpos_from_plan(plan.configuration[0], plan.q_rad[0, cols], DEFAULT_SINK_M)
    np.testing.assert_allclose(model.key(STAND_KEY).qpos, walk_qpos, rtol=0, atol=1e-15)
    knee = model.key(STAND_KEY).qpos[model.joint("left_knee").qposadr[0]]
    assert knee == plan.q_rad[0, plan.joint_names.index("left_knee")]


def test_sensors_exist_with_their_types(scene):
    _, _, _, model = scene
    for sensor, (kind, site) in SENSORS.items():
        s = model.sensor(sensor)
        assert s.type == TYPES[kind], sensor
        assert s.objtype == mujoco.mjtObj.mjOBJ_SITE
        assert model.site(s.objid[0]).name == site
    assert model.site_bodyid[model.site(IMU_SITE).id] == model.body("trunk").id
    for side in ("left", "right"):
        # the ankle site is on the body that carries the sole: the foot below the ankle
        assert (model.site_bodyid[model.site(f"{side}_ankle").id]
                == model.geom_bodyid[model.geom(f"{side}_sole").id])


def test_imu_reads_the_upright_trunk(scene):
    _, _, _, model = scene
    model = mujoco.MjModel.from_xml_path(str(scene[2]))
    assert model.sensor_delay[model.sensor("imu_orientation").id] > 0  # T_sc, as encoders
    model.sensor_delay[:] = 0.0  # the value computed now, not the (empty) history's
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key(STAND_KEY).id)
    mujoco.mj_forward(model, data)
    np.testing.assert_allclose(data.sensor("imu_orientation").data, [1, 0, 0, 0], atol=1e-9)
    assert data.sensor("imu_gyro").data.tolist() == [0.0, 0.0, 0.0]


def test_sensors_do_not_change_the_physics(scene):
    _, _, _, model = scene
    runs = []
    for disable in (False, True):
        m = mujoco.MjModel.from_xml_path(str(scene[2]))
        if disable:
            m.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_SENSOR
        d = mujoco.MjData(m)
        mujoco.mj_resetDataKeyframe(m, d, m.key(STAND_KEY).id)
        mujoco.mj_step(m, d, 500)
        runs.append(d.qpos.copy())
    np.testing.assert_array_equal(runs[0], runs[1])


def test_readme_says_what_is_in_the_files(scene):
    name, robot, _, model = scene
    text = (robot.mjcf_path.parent / README_FILE).read_text()
    assert f"MuJoCo\n{mujoco.__version__}" in text or f"MuJoCo {mujoco.__version__}" in text
    assert "scripts/generate_models.py" in text and "Units" in text
    for joint in robot.joint_names:
        assert f"`{joint}`" in text and f"`{joint}_motor`" in text
    for sensor in SENSORS:
        assert f"`{sensor}`" in text
    assert f"`{STAND_KEY}`" in text and SCENE_FILE in text
    assert model.nkey == 1
