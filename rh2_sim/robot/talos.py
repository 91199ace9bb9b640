"""Talos's legs as a :class:`RobotDescription` (the same 12-joint layout as RH-2).

Read from the installed package's URDF (:mod:`rh2_sim.robot.talos_source`) with Pinocchio:

* the 12 leg joints ``leg_{side}_{1..6}_joint`` become ``{side}_{hip_yaw, hip_roll,
  hip_pitch, knee, ankle_pitch, ankle_roll}`` — Talos's axes are z, x, y, y, y, x, checked
  here, as are the URDF's unrotated joint origins the writers need;
* each leg link keeps Talos's own inertial (the fixed links Pinocchio merges into it, the
  sole link of 0.01 kg, included);
* everything above the hips (``base_link``, torso, arms, grippers, head) is fixed at the
  SRDF's ``half_sitting`` posture and lumped into one ``trunk`` link with the frame of
  ``base_link``, so the total mass is Talos's;
* ``{side}_foot`` = ``{side}_sole`` = Talos's ``{side}_sole_link`` (sole centre on the
  sole plane, 0.107 m below the ankle); the sole is the SRDF's foot rectangle centred there.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from functools import cache

import numpy as np
import pinocchio as pin

from rh2_sim.errors import ConfigError
from rh2_sim.robot.description import Frame, Joint, Link, RobotDescription, Sole
from rh2_sim.robot.leg_geometry import leg_geometry
from rh2_sim.robot.rh2 import LEG_JOINTS, SIDES
from rh2_sim.robot.solids import MassProperties
from rh2_sim.robot.talos_source import TalosSource, talos_source, xml_value

__all__ = ["talos_description", "talos_joint_name", "talos_crouch_m",
           "talos_velocity_limits_rad_s", "SOLE_THICKNESS_M"]

SOLE_THICKNESS_M = 0.01
"""Height of the sole collision box above the sole plane [m] (only its bottom touches)."""
_AXES = {"hip_yaw": (0.0, 0.0, 1.0), "hip_roll": (1.0, 0.0, 0.0), "hip_pitch": (0.0, 1.0, 0.0),
         "knee": (0.0, 1.0, 0.0), "ankle_pitch": (0.0, 1.0, 0.0),
         "ankle_roll": (1.0, 0.0, 0.0)}
_ROT_TOL = 1e-12


def talos_joint_name(joint: str) -> str:
    """Talos's name of one of our leg joints (``left_knee`` → ``leg_left_4_joint``)."""
    side, kind = joint.split("_", 1)
    return f"leg_{side}_{LEG_JOINTS.index(kind) + 1}_joint"


@cache
def _full_model(source: TalosSource) -> pin.Model:
    return pin.buildModelFromUrdf(str(source.urdf_path), pin.JointModelFreeFlyer())


def _mass_properties(inertia: pin.Inertia) -> MassProperties:
    com = np.array(inertia.lever, dtype=float)
    rot = np.array(inertia.inertia, dtype=float)
    com.setflags(write=False)
    rot.setflags(write=False)
    return MassProperties(float(inertia.mass), com, rot)


def _half_sitting_q(model: pin.Model, source: TalosSource) -> np.ndarray:
    q = pin.neutral(model)  # root at the origin, upright
    for name, value in source.half_sitting_rad.items():
        if model.existJointName(name):
            q[model.joints[model.getJointId(name)].idx_q] = value
    return q


def _trunk(model: pin.Model, source: TalosSource, leg_ids: set[int]) -> Link:
    data = model.createData()
    pin.forwardKinematics(model, data, _half_sitting_q(model, source))
    total = pin.Inertia.Zero()
    for jid in range(1, model.njoints):
        if jid not in leg_ids:
            total += data.oMi[jid].act(model.inertias[jid])
    return Link("trunk", inertial=_mass_properties(total))


def _urdf_joints(source: TalosSource) -> dict[str, ET.Element]:
    root = ET.parse(source.urdf_path).getroot()
    return {xml_value(j, "", "name", source.urdf_path): j for j in root.findall("joint")}


@cache
def talos_description(source: TalosSource | None = None) -> RobotDescription:
    """Talos's legs and lumped upper body (joints in ``JOINT_NAMES`` order)."""
    source = source or talos_source()
    model = _full_model(source)
    xml_joints = _urdf_joints(source)
    names = [f"{s}_{j}" for s in SIDES for j in LEG_JOINTS]
    ids = {n: model.getJointId(talos_joint_name(n)) for n in names}
    for name, jid in ids.items():
        if jid >= model.njoints:
            raise ConfigError(f"{source.urdf_path}: no joint {talos_joint_name(name)!r}")
    links, joints, frames, soles = [_trunk(model, source, set(ids.values()))], [], [], []
    length_m, width_m, _ = source.foot_size_m
    for side in SIDES:
        parent = "trunk"
        for kind in LEG_JOINTS:
            name = f"{side}_{kind}"
            jid, el = ids[name], xml_joints[talos_joint_name(name)]
            placement = model.jointPlacements[jid]
            axis = tuple(float(v) for v in xml_value(el, "axis", "xyz", source.urdf_path).split())
            if np.max(np.abs(placement.rotation - np.eye(3))) > _ROT_TOL or axis != _AXES[kind]:
                raise ConfigError(f"{talos_joint_name(name)}: expected an unrotated origin and "
                                  f"axis {_AXES[kind]} for {name}, got axis {axis}")
            child = xml_value(el, "child", "link", source.urdf_path)
            lower, upper = (float(xml_value(el, "limit", a, source.urdf_path))
                            for a in ("lower", "upper"))
            links.append(Link(child, inertial=_mass_properties(model.inertias[jid])))
            joints.append(Joint(name, parent, child, tuple(placement.translation.tolist()),
                                axis, lower, upper))
            parent = child
        sole = model.frames[model.getFrameId(f"{side}_sole_link")].placement
        if np.max(np.abs(sole.rotation - np.eye(3))) > _ROT_TOL:
            raise ConfigError(f"{side}_sole_link: expected a sole frame parallel to the foot")
        centre = tuple(sole.translation.tolist())
        frames += [Frame(f"{side}_foot", parent, centre), Frame(f"{side}_sole", parent, centre)]
        soles.append(Sole(f"{side}_sole", parent, centre, length_m, width_m, SOLE_THICKNESS_M))
    return RobotDescription("talos", "trunk", tuple(links), tuple(joints), tuple(frames),
                            tuple(soles))


def talos_crouch_m() -> float:
    """Trunk lowered below its straight-leg height in the SRDF's ``half_sitting`` [m]."""
    return (leg_geometry(talos_description()).hip_height_straight_m
            - talos_source().half_sitting_root_height_m)


def talos_velocity_limits_rad_s(source: TalosSource | None = None) -> dict[str, float]:
    """Talos's own URDF ``<limit velocity>`` of each of our leg joints [rad/s]."""
    source = source or talos_source()
    xml_joints = _urdf_joints(source)
    return {n: float(xml_value(xml_joints[talos_joint_name(n)], "limit", "velocity",
                               source.urdf_path))
            for n in (f"{s}_{j}" for s in SIDES for j in LEG_JOINTS)}
