"""Build the MuJoCo model of a :class:`RobotDescription` with ``mujoco.MjSpec``.

The link tree is built first (free-floating root, hinge joints with limits, explicit
inertials, visual geoms that touch nothing, sole boxes that touch only the floor); then, if
an ``add_drive`` callable is given, it is called once per joint to add that joint's actuator
elements. The drive builder lives in the plant layer; this module does not import it.

Default classes (one per robot, ``<default class="rh2">``): ``visual`` (geoms that touch
nothing), ``sole`` (the contact boxes), ``frame`` (sites). Sensors (read-only, no effect on
the physics): a trunk IMU (``imu`` site at the root body's origin: ``framequat``, ``gyro``,
``accelerometer``) and a 6-axis force/torque sensor at each ankle (``<side>_ankle`` site at
the origin of the sole's body, the ankle-roll joint: ``force`` and ``torque``, the
interaction between the foot and the link above it, in the site frame), delayed by the
bus's T_sc like the encoders (MuJoCo sensor history).
:data:`SENSORS` names them. ``floor=False`` leaves out floor and light (the robot file that
a ``scene.xml`` includes, :func:`scene_mjcf`).

Collision filter (MuJoCo: two geoms collide if ``contype1 & conaffinity2`` or
``contype2 & conaffinity1``): floor ``contype 0 / conaffinity 1``, soles ``1 / 0``, every
other geom ``0 / 0``. So soles touch the floor, never each other, and links and trunk touch
nothing.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping

import mujoco
import numpy as np

from rh2_sim.errors import ConfigError
from rh2_sim.params import ActuatorParams, BusParams
from rh2_sim.physics_steps import WALK_PHYSICS_STEP_S
from rh2_sim.robot.contact import CONDIM, STANDARD_GRAVITY_M_S2, ContactParams
from rh2_sim.robot.description import RobotDescription
from rh2_sim.robot.solids import Solid

__all__ = ["build_spec", "to_mjcf", "scene_mjcf", "robot_sensors", "DriveBuilder",
           "FLOOR_NAME", "ROOT_JOINT_NAME", "IMU_SITE", "DEFAULT_TIMESTEP_S",
           "CORNERS_PER_SOLE"]

FLOOR_NAME = "floor"
ROOT_JOINT_NAME = "root"
DEFAULT_TIMESTEP_S = WALK_PHYSICS_STEP_S
"""Physics step of the generated model files [s]: the walk's
(:data:`rh2_sim.physics_steps.WALK_PHYSICS_STEP_S`, 0.2 ms)."""
CORNERS_PER_SOLE = 4
"""A flat sole box on the floor gives MuJoCo's box–plane collision four corner contacts:
the support polygon is exactly the sole rectangle."""
VISUAL_GROUP = 1
SOLE_GROUP = 3
FRAME_GROUP = 4
IMU_SITE = "imu"
"""Trunk IMU site (the root body's origin)."""

DriveBuilder = Callable[..., object]
"""``add_drive(spec, parent_body, joint_name, params, bus, pos=…, axis=…)`` — the signature
of :func:`rh2_sim.plant.add_joint_drive`; called once per joint, ``pos``/``axis`` being the
link hinge's in the parent body's frame."""

_CYL_QUAT = {"x": (np.sqrt(0.5), 0.0, np.sqrt(0.5), 0.0),
             "y": (np.sqrt(0.5), -np.sqrt(0.5), 0.0, 0.0),
             "z": (1.0, 0.0, 0.0, 0.0)}


def robot_sensors(description: RobotDescription) -> dict[str, tuple[str, str]]:
    """Sensor name → (MuJoCo sensor type, site) of ``description``'s generated model: the
    trunk IMU and each ankle's force and torque."""
    sensors = {f"{IMU_SITE}_orientation": ("framequat", IMU_SITE),
               f"{IMU_SITE}_gyro": ("gyro", IMU_SITE),
               f"{IMU_SITE}_accelerometer": ("accelerometer", IMU_SITE)}
    for sole in description.soles:
        site = _ankle_site(sole.name)
        sensors[f"{site}_force"] = ("force", site)
        sensors[f"{site}_torque"] = ("torque", site)
    return sensors


def _ankle_site(sole_name: str) -> str:
    return sole_name.removesuffix("_sole") + "_ankle"


_SENSOR_TYPES = {"framequat": mujoco.mjtSensor.mjSENS_FRAMEQUAT,
                 "gyro": mujoco.mjtSensor.mjSENS_GYRO,
                 "accelerometer": mujoco.mjtSensor.mjSENS_ACCELEROMETER,
                 "force": mujoco.mjtSensor.mjSENS_FORCE,
                 "torque": mujoco.mjtSensor.mjSENS_TORQUE}


def _add_sensors(spec: mujoco.MjSpec, description: RobotDescription,
                 bodies: dict[str, mujoco.MjsBody], frame: mujoco.MjsDefault,
                 bus: BusParams) -> None:
    bodies[description.root].add_site(frame, name=IMU_SITE, pos=[0.0, 0.0, 0.0])
    for sole in description.soles:
        bodies[sole.link].add_site(frame, name=_ankle_site(sole.name), pos=[0.0, 0.0, 0.0])
    n_sc = round(bus.sensor_delay_s / spec.option.timestep)  # whole: checked by the drives
    n_jitter = round(bus.faults.sensor_jitter_s / spec.option.timestep)  # (the same)
    for name, (kind, site) in robot_sensors(description).items():
        sensor = spec.add_sensor(name=name, type=_SENSOR_TYPES[kind],
                                 objtype=mujoco.mjtObj.mjOBJ_SITE, objname=site)
        # the encoders' T_sc (rh2_sim.plant.add_joint_drive): after mj_step a sensor holds
        # the value computed at the step's start, so a history delay of n_sc − 1 steps
        # reads the value at t − T_sc at a tick t (T_sc <= one step: one step old)
        if n_sc > 1:
            sensor.nsample = n_sc - 1
            sensor.delay = (n_sc - 1) * spec.option.timestep
        if n_jitter > 0:  # jitter reads up to n_jitter older samples from the history
            sensor.nsample = max(n_sc, 1) + n_jitter


def _classes(spec: mujoco.MjSpec, robot: str,
             contact: ContactParams) -> dict[str, mujoco.MjsDefault]:
    """The robot's default classes: ``visual``, ``sole`` and ``frame`` under ``robot``."""
    top = spec.add_default(robot, spec.default)
    visual = spec.add_default("visual", top)
    visual.geom.contype, visual.geom.conaffinity = 0, 0
    visual.geom.group, visual.geom.mass = VISUAL_GROUP, 0.0
    sole = spec.add_default("sole", top)
    sole.geom.type = mujoco.mjtGeom.mjGEOM_BOX
    sole.geom.contype, sole.geom.conaffinity, sole.geom.priority = 1, 0, 1
    sole.geom.condim = CONDIM
    sole.geom.friction = [contact.friction, 0.0, 0.0]
    sole.geom.solimp = list(contact.solimp)
    sole.geom.group, sole.geom.mass = SOLE_GROUP, 0.0
    sole.geom.rgba = [0.1, 0.1, 0.1, 0.0]
    frame = spec.add_default("frame", top)
    frame.site.size = [0.005, 0.0, 0.0]
    frame.site.group = FRAME_GROUP
    return {"visual": visual, "sole": sole, "frame": frame}


def _add_floor(spec: mujoco.MjSpec) -> None:
    world = spec.worldbody
    world.add_light(name="sun", pos=[0.0, -1.0, 3.0], dir=[0.0, 0.3, -1.0],
                    type=mujoco.mjtLightType.mjLIGHT_DIRECTIONAL)
    world.add_geom(name=FLOOR_NAME, type=mujoco.mjtGeom.mjGEOM_PLANE, size=[0.0, 0.0, 0.05],
                   contype=0, conaffinity=1, rgba=[0.82, 0.84, 0.86, 1.0])


def scene_mjcf(robot_file: str, name: str) -> str:
    """MJCF text of ``name``'s scene: floor and light, and ``<include file=robot_file>``
    (the robot alone, written by :func:`build_spec` with ``floor=False``)."""
    spec = mujoco.MjSpec()
    spec.modelname = name
    spec.compiler.degree = False
    _add_floor(spec)
    text = to_mjcf(spec)
    head, rest = text.split("\n", 1)
    return f'{head}\n  <include file="{robot_file}"/>\n\n{rest}'


def _visual(body: mujoco.MjsBody, solid: Solid, name: str,
            visual: mujoco.MjsDefault) -> None:
    g = body.add_geom(visual, name=name, pos=list(solid.center_m), rgba=list(solid.rgba))
    if solid.shape == "box":
        g.type = mujoco.mjtGeom.mjGEOM_BOX
        g.size = 0.5 * np.asarray(solid.size_m)
    elif solid.shape == "sphere":
        g.type = mujoco.mjtGeom.mjGEOM_SPHERE
        g.size = [solid.size_m[0], 0.0, 0.0]
    else:
        g.type = mujoco.mjtGeom.mjGEOM_CYLINDER
        g.size = [solid.size_m[0], 0.5 * solid.size_m[1], 0.0]
        g.quat = list(_CYL_QUAT[solid.axis])


def _inertial(body: mujoco.MjsBody, description: RobotDescription, link: str) -> None:
    mp = description.link(link).mass_properties
    i = mp.inertia_kg_m2
    body.explicitinertial = True
    body.mass = mp.mass_kg
    body.ipos = mp.com_m
    body.fullinertia = [i[0, 0], i[1, 1], i[2, 2], i[0, 1], i[0, 2], i[1, 2]]


def build_spec(
    description: RobotDescription,
    contact: ContactParams | None = None,
    drives: Mapping[str, ActuatorParams] | None = None,
    add_drive: DriveBuilder | None = None,
    bus: BusParams | None = None,
    timestep_s: float = DEFAULT_TIMESTEP_S,
    root_height_m: float = 0.0,
    floor: bool = True,
) -> mujoco.MjSpec:
    """The MuJoCo spec of ``description`` standing on a floor (``floor=False``: the robot
    alone, no floor and no light), with its default classes and :func:`robot_sensors`.

    ``drives`` maps joint name → actuator parameters; with ``add_drive`` each joint gets
    ``add_drive(spec, parent_body, joint_name, drives[joint_name], bus, pos=, axis=)``
    (``bus`` defaults to ``BusParams()``, whose delays must be multiples of ``timestep_s``).
    ``root_height_m`` is the root body's height in ``qpos0`` [m].
    """
    contact = contact or ContactParams()
    spec = mujoco.MjSpec()
    spec.modelname = description.name
    spec.compiler.degree = False
    spec.compiler.autolimits = True
    spec.option.timestep = timestep_s
    spec.option.gravity = [0.0, 0.0, -STANDARD_GRAVITY_M_S2]
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    classes = _classes(spec, description.name, contact)
    world = spec.worldbody
    if floor:
        _add_floor(spec)

    bodies = {description.root: world.add_body(name=description.root,
                                                pos=[0.0, 0.0, root_height_m])}
    bodies[description.root].add_freejoint(name=ROOT_JOINT_NAME)
    for joint in description.joints:
        body = bodies[joint.parent].add_body(name=joint.child, pos=list(joint.origin_m))
        body.add_joint(name=joint.name, type=mujoco.mjtJoint.mjJNT_HINGE,
                       axis=list(joint.axis), range=[joint.lower_rad, joint.upper_rad],
                       limited=mujoco.mjtLimited.mjLIMITED_TRUE)
        bodies[joint.child] = body
    for link in description.links:
        _inertial(bodies[link.name], description, link.name)
        for k, solid in enumerate(link.solids):
            _visual(bodies[link.name], solid, f"{link.name}_visual{k}", classes["visual"])
    for frame in description.frames:
        bodies[frame.parent].add_site(classes["frame"], name=frame.name,
                                      pos=list(frame.position_m))
    # Â of each sole body (its translational invweight0) sets the contact's solref.
    compiled = spec.compile()
    n_contacts = CORNERS_PER_SOLE * len(description.soles)
    for sole in description.soles:
        solref = contact.solref(description.total_mass_kg, n_contacts,
                                float(compiled.body(sole.link).invweight0[0]))
        bodies[sole.link].add_geom(
            classes["sole"], name=sole.name, pos=list(sole.box_center_m),
            size=0.5 * np.asarray(sole.box_size_m), solref=list(solref))
    if add_drive is not None:
        drives = drives or {}
        missing = sorted(set(description.joint_names) - set(drives))
        if missing:
            raise ConfigError(f"drives must cover every joint; missing: {', '.join(missing)}")
        for joint in description.joints:
            add_drive(spec, bodies[joint.parent], joint.name, drives[joint.name],
                      bus or BusParams(), pos=joint.origin_m, axis=joint.axis)
    _add_sensors(spec, description, bodies, classes["frame"], bus or BusParams())
    return spec


def to_mjcf(spec: mujoco.MjSpec) -> str:
    """The MJCF text of ``spec`` as written (``savecompiled`` off), so numbers keep full
    precision and the file compiles to the same model."""
    spec.compiler.savecompiled = False
    spec.compiler.savecanonical = False
    return spec.to_xml()
