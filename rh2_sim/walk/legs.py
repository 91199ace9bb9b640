"""A registered robot's legs (RH-2, Talos, :data:`rh2_sim.robot.ROBOTS`) as a
:class:`~rh2_sim.plant.Plant`: every joint with its full drive."""

from __future__ import annotations

from dataclasses import dataclass, replace

import mujoco
import numpy as np

from rh2_sim.params import BusParams
from rh2_sim.params.disturbances import PlantErrors
from rh2_sim.params.thermal import ThermalConditions
from rh2_sim.physics_steps import WALK_PHYSICS_STEP_S
from rh2_sim.plant import DriveElements, Plant, add_joint_drive
from rh2_sim.robot import ContactParams, build_spec, load_actuators
from rh2_sim.robot.mjcf import ROOT_JOINT_NAME
from rh2_sim.robot.registry import DEFAULT_ROBOT, robot_entry

__all__ = ["LegPlant", "build_leg_plant", "PAYLOAD_BODY", "PAYLOAD_RADIUS_M"]

PAYLOAD_BODY = "payload"
"""The body a ``[plant]`` payload adds to the simulated model (welded to the trunk)."""
PAYLOAD_RADIUS_M = 0.05
"""The payload's inertia is a solid sphere's of this radius [m] (2/5 m r²)."""


@dataclass(frozen=True)
class LegPlant:
    """The legs' plant and what the walk needs besides it."""

    plant: Plant
    """Layout (1, n), columns in ``joint_names`` order (the robot's)."""
    joint_names: tuple[str, ...]
    stiffness_nm_per_rad: np.ndarray
    """Joint spring stiffness c per joint [N·m/rad], shape (n,)."""
    peak_current_a: np.ndarray
    """Driver current clamp per joint [A], shape (n,)."""
    peak_torque_nm: np.ndarray
    """Joint peak torque rating per joint [N·m], shape (n,)."""

    @property
    def model(self) -> mujoco.MjModel:
        return self.plant.model

    def qpos_from_plan(self, configuration: np.ndarray, joint_positions_rad: np.ndarray,
                       sink_m: float) -> np.ndarray:
        """MuJoCo ``qpos`` from a Pinocchio free-flyer configuration (x, y, z, qx, qy, qz,
        qw, …) and joint angles in ``joint_names`` order [rad]; the base is lowered by the
        contact's resting sink ``sink_m`` [m]. Rotors stay at ``qpos0``."""
        m = self.model
        qpos = m.qpos0.copy()
        adr = m.joint(ROOT_JOINT_NAME).qposadr[0]
        x, y, z, qx, qy, qz, qw = configuration[:7]
        qpos[adr:adr + 7] = [x, y, z - sink_m, qw, qx, qy, qz]
        qpos[self.plant.link_qpos[0]] = joint_positions_rad
        return qpos


def build_leg_plant(bus: BusParams, physics_step_s: float = WALK_PHYSICS_STEP_S,
                    robot: str = DEFAULT_ROBOT,
                    errors: PlantErrors | None = None,
                    thermal: ThermalConditions | None = None) -> LegPlant:
    """Compile the registered ``robot`` standing on the floor with every joint's drive
    (``models/<robot>`` actuators), bus delays ``bus`` and physics step ``physics_step_s``
    [s]. The trunk IMU and ankle force/torque sensors are delayed by the bus's T_sc like
    the encoders (:func:`rh2_sim.robot.build_spec`).

    ``errors`` (default: none) makes the simulated robot differ from the nominal one the
    planner and the controllers know: a payload body welded to the trunk, the sole–floor
    friction, every spring's stiffness and every drive's Coulomb and viscous friction
    scaled, backlash and load-dependent friction added. The returned
    ``stiffness_nm_per_rad``, ``peak_*`` stay the nominal ratings.
    ``thermal`` (default: off) puts every motor's winding-temperature model on."""
    selected = robot_entry(robot)
    errors = errors or PlantErrors()
    actuators = _with_encoders(load_actuators(selected.actuators_path), errors)
    elements: dict[str, DriveElements] = {}

    def record(*args, **kwargs) -> DriveElements:
        el = add_joint_drive(*args, **kwargs) if thermal is None else \
            add_joint_drive(*args, thermal=thermal, **kwargs)
        elements[el.joint] = el
        return el

    spec = build_spec(selected.description(),
                      drives={n: a.params for n, a in actuators.items()},
                      add_drive=record, bus=bus, timestep_s=physics_step_s,
                      root_height_m=selected.root_height_m())
    if errors.payload_kg > 0.0:
        mass = errors.payload_kg
        spec.body(selected.description().root).add_body(
            name=PAYLOAD_BODY, pos=list(errors.payload_offset_m), mass=mass,
            inertia=[0.4 * mass * PAYLOAD_RADIUS_M ** 2] * 3, explicitinertial=True)
    model = spec.compile()
    names = selected.joint_names
    if not errors.nominal:
        soles = [model.geom(sole.name).id for sole in selected.description().soles]
        elements = _scale_model(model, elements, errors, soles)
    ratio = np.array([[actuators[n].params.gear.ratio for n in names]])
    plant = Plant(model, [[elements[n] for n in names]], ratio)
    return LegPlant(
        plant=plant,
        joint_names=names,
        stiffness_nm_per_rad=np.array([actuators[n].params.stiffness_nm_per_rad
                                       for n in names]),
        peak_current_a=np.array([actuators[n].params.motor.current_limit_a for n in names]),
        peak_torque_nm=np.array([actuators[n].peak_torque_nm for n in names]),
    )


def _with_encoders(actuators: dict, errors: PlantErrors) -> dict:
    """The actuators with ``errors``' encoder counts on every joint (where given, > 0);
    unchanged (the same objects) when neither is."""
    link, motor = errors.link_encoder_counts_per_rev, errors.motor_encoder_counts_per_rev
    if not (link or motor):
        return actuators
    out = {}
    for n, a in actuators.items():
        enc = a.params.encoder
        enc = replace(enc, link_counts_per_rev=link or enc.link_counts_per_rev,
                      motor_counts_per_rev=motor or enc.motor_counts_per_rev)
        out[n] = replace(a, params=replace(a.params, encoder=enc))
    return out


def _scale_model(model: mujoco.MjModel, elements: dict[str, DriveElements],
                 errors: PlantErrors, soles: list[int]) -> dict[str, DriveElements]:
    """Apply ``errors``' floor friction and scales to the compiled ``model`` (in place);
    return the drive elements with the Coulomb asymmetry scaled as well. ``soles``: the
    sole geoms (their priority makes their friction the sole–floor contact's)."""
    model.geom_friction[soles, 0] = errors.floor_friction
    model.tendon_stiffness[:] *= errors.stiffness_scale  # the drives' springs
    model.dof_frictionloss[:] *= errors.friction_scale
    model.dof_damping[:] *= errors.friction_scale
    if errors.backlash_rad > 0.0:  # the drives' springs: dead band ±b/2 wider
        model.tendon_lengthspring[:, 0] -= 0.5 * errors.backlash_rad
        model.tendon_lengthspring[:, 1] += 0.5 * errors.backlash_rad
    return {n: replace(el, coulomb_asymmetry_nm=el.coulomb_asymmetry_nm * errors.friction_scale,
                       load_friction_coefficient=el.load_friction_coefficient
                       * errors.friction_scale + errors.load_friction_coefficient)
            for n, el in elements.items()}


DEFAULT_SINK_M = ContactParams().sink_m
"""Resting sink of the soles into the floor [m] (the base starts that much lower)."""
