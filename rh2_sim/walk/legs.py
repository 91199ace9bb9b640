"""A registered robot's legs (RH-2, Talos, :data:`rh2_sim.robot.ROBOTS`) as a
:class:`~rh2_sim.plant.Plant`: every joint with its full drive."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, replace

import mujoco
import numpy as np

from rh2_sim.errors import ParameterError
from rh2_sim.params import ActuatorParams, BusParams, friction_bias_on_purpose
from rh2_sim.params.disturbances import PlantErrors
from rh2_sim.params.thermal import ThermalConditions
from rh2_sim.physics_steps import WALK_PHYSICS_STEP_S
from rh2_sim.plant import DriveElements, Plant, add_joint_drive
from rh2_sim.robot import ContactParams, build_spec, load_actuators
from rh2_sim.robot.mjcf import ROOT_JOINT_NAME
from rh2_sim.robot.registry import DEFAULT_ROBOT, robot_entry

__all__ = ["LegPlant", "build_leg_plant", "PAYLOAD_BODY", "PAYLOAD_RADIUS_M", "DRIVE_SCALES",
           "scaled_drive"]

PAYLOAD_BODY = "payload"
"""The body a ``[plant]`` payload adds to the simulated model (welded to the trunk)."""
PAYLOAD_RADIUS_M = 0.05
"""The payload's inertia is a solid sphere's of this radius [m] (2/5 m r²)."""

DRIVE_SCALES: dict[str, str] = {
    "c": "spring stiffness c",
    "C_t": "Coulomb friction C_t",
    "f_t": "viscous friction f_t",
    "dC_t": "Coulomb friction difference ΔC_t",
    "J_m": "rotor inertia J_m",
    "R_m": "terminal resistance R",
    "L_m": "terminal inductance L",
    "K_t": "torque constant K_t",
}
"""The drive parameters a per-joint scale may multiply (Table 2 symbols)."""


def scaled_drive(params: ActuatorParams, scales: Mapping[str, float]) -> ActuatorParams:
    """``params`` with each parameter named in ``scales`` (a key of :data:`DRIVE_SCALES`)
    multiplied by its factor [-]."""
    unknown = sorted(set(scales) - set(DRIVE_SCALES))
    if unknown:
        raise ParameterError("drive scale", unknown[0], "one of " + ", ".join(DRIVE_SCALES))
    f = {k: float(scales.get(k, 1.0)) for k in DRIVE_SCALES}
    m, fr = params.motor, params.friction
    motor = replace(m, resistance_ohm=m.resistance_ohm * f["R_m"],
                    inductance_h=m.inductance_h * f["L_m"],
                    torque_constant_nm_per_a=m.torque_constant_nm_per_a * f["K_t"],
                    rotor_inertia_kg_m2=m.rotor_inertia_kg_m2 * f["J_m"])
    with friction_bias_on_purpose():  # a drawn |ΔC_t| > C_t is what the draw says
        friction = replace(fr, coulomb_nm=fr.coulomb_nm * f["C_t"],
                           viscous_nm_s_per_rad=fr.viscous_nm_s_per_rad * f["f_t"],
                           coulomb_asymmetry_nm=fr.coulomb_asymmetry_nm * f["dC_t"])
    return replace(params, motor=motor, friction=friction,
                   stiffness_nm_per_rad=params.stiffness_nm_per_rad * f["c"])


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
                    thermal: ThermalConditions | None = None,
                    drive_scales: Mapping[str, Mapping[str, float]] | None = None) -> LegPlant:
    """Compile the registered ``robot`` standing on the floor with every joint's drive
    (``models/<robot>`` actuators), bus delays ``bus`` and physics step ``physics_step_s``
    [s]. The trunk IMU and ankle force/torque sensors are delayed by the bus's T_sc like
    the encoders (:func:`rh2_sim.robot.build_spec`).

    ``errors`` (default: none) makes the simulated robot differ from the nominal one the
    planner and the controllers know: a payload body welded to the trunk, the sole–floor
    friction, every spring's stiffness and every drive's Coulomb and viscous friction
    scaled, backlash and load-dependent friction added. ``drive_scales`` (default: none)
    multiplies, per joint name, the drive parameters it names (:func:`scaled_drive`; the
    walk study's draws). The returned ``stiffness_nm_per_rad``, ``peak_*`` stay the nominal
    ratings. ``thermal`` (default: off) puts every motor's winding-temperature model on."""
    selected = robot_entry(robot)
    errors = errors or PlantErrors()
    actuators = _with_encoders(load_actuators(selected.actuators_path), errors)
    elements: dict[str, DriveElements] = {}

    def record(*args, **kwargs) -> DriveElements:
        el = add_joint_drive(*args, **kwargs) if thermal is None else \
            add_joint_drive(*args, thermal=thermal, **kwargs)
        elements[el.joint] = el
        return el

    drives = {n: a.params for n, a in actuators.items()}
    for joint, scales in (drive_scales or {}).items():
        if joint not in drives:
            raise ParameterError("drive scale joint", joint, "a joint of " + ", ".join(drives))
        drives[joint] = scaled_drive(drives[joint], scales)
    spec = build_spec(selected.description(),
                      drives=drives,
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


def _with_encoders(actuators: Mapping, errors: PlantErrors) -> Mapping:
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
