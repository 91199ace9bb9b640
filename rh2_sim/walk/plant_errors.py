"""Checks of a walk's disturbances and model errors against the simulated robot, before any
planning: pushes on bodies it has, on the physics-step grid; a payload its actuators can
hold at stance."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin

from rh2_sim.errors import ParameterError
from rh2_sim.params.disturbances import PlantErrors
from rh2_sim.robot import load_actuators
from rh2_sim.robot.registry import robot_entry
from rh2_sim.robot.stances import pinocchio_model, single_support_pose, standing_pose
from rh2_sim.robot.statics import static_torques
from rh2_sim.simulation.pushes import PushSchedule
from rh2_sim.walk.legs import PAYLOAD_RADIUS_M, build_leg_plant

if TYPE_CHECKING:
    from rh2_sim.walk.config import WalkConfig

__all__ = ["check_walk_plant", "payload_stance_torques"]


def payload_stance_torques(robot: str, errors: PlantErrors) -> dict[str, np.ndarray]:
    """Static joint torques [N·m] (:func:`rh2_sim.robot.statics.static_torques`) of the
    robot carrying ``errors``' payload, at its standing pose (both soles) and its
    single-support poses (each sole alone), in the robot's joint order; by stance name."""
    entry = robot_entry(robot)
    model = pin.Model(pinocchio_model(entry))
    mass = errors.payload_kg
    trunk = model.frames[model.getFrameId(entry.description().root)].parentJoint
    model.inertias[trunk] = model.inertias[trunk] + pin.Inertia(
        mass, np.array(errors.payload_offset_m), np.eye(3) * 0.4 * mass * PAYLOAD_RADIUS_M ** 2)
    soles = [s.name for s in entry.description().soles]
    out = {"standing": static_torques(standing_pose(entry), soles, model)}
    for sole in soles:
        side = sole.removesuffix("_sole")
        out[f"single support on the {side} foot"] = static_torques(
            single_support_pose(entry, side), (sole,), model)
    return out


def check_walk_plant(config: WalkConfig) -> None:
    """Refuse, in one line, a push on a body the simulated model lacks (listing its bodies)
    or off the physics-step grid, and a payload that needs more than a joint's peak torque
    at stance (naming the joint, the stance and both torques)."""
    sc = config.scenario
    legs = build_leg_plant(sc.bus, config.physics_step_s, config.robot, sc.plant)
    PushSchedule(sc.disturbances, legs.model, config.physics_step_s)
    if sc.plant.payload_kg <= 0.0:
        return
    entry = robot_entry(config.robot)
    actuators = load_actuators(entry.actuators_path)
    for stance, tau in payload_stance_torques(config.robot, sc.plant).items():
        for name, t in zip(entry.joint_names, tau, strict=True):
            peak = actuators[name].peak_torque_nm
            if abs(t) > peak:
                raise ParameterError(
                    "plant.payload_kg", sc.plant.payload_kg,
                    f"a payload the actuators hold at stance: at {stance} joint {name} "
                    f"needs |τ| = {abs(t):.1f} N·m, above its peak torque {peak:.1f} N·m")
