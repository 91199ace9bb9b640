"""One joint's actuator as native MuJoCo elements, added to any :class:`mujoco.MjSpec`.

The single builder used by the one-joint fixture and by every leg joint of the humanoid.
For a joint named ``j`` whose link hinge ``j`` already exists, :func:`add_joint_drive` adds

- body ``j_rotor`` (child of the link's parent, massless) with hinge ``j_rotor``: the motor
  shaft θ_m [rad, motor side], ``armature`` J_m, ``damping`` the motor-side viscous
  friction, ``frictionloss`` the Coulomb friction C_t (Eq. 6);
- fixed tendon ``j_spring`` of length θ_m/N − θ_l with ``stiffness`` c and zero rest
  length: the flexible joint of Eq. 7 (the spring torque reaches the rotor divided by N);
- actuator ``j_motor``: a ``<dcmotor>`` with inductance (current as activation state),
  voltage clamp, the driver's Siciliano loop as on-board controller (inputs ``pos vel ff``),
  or a raw ``voltage`` input for open-loop use; its controls are delayed by T_ca; with
  ``thermal`` conditions also its winding-temperature state (:mod:`rh2_sim.plant.thermal`);
- sensors ``j_link_pos`` (absolute encoder, delayed by T_sc) and ``j_motor_pos``.

Encoder quantisation (``params.encoder``, :mod:`rh2_sim.params.encoder`) is applied by the
:class:`~rh2_sim.plant.plant.Plant` when it reads the encoders; a quantised motor encoder
moves the control delay T_ca from MuJoCo's actuator history into the plant's stepping.
Backlash b (``ActuatorParams.backlash_rad``) is the spring tendon's dead band
``springlength = (−b/2, b/2)``: zero torque inside, the linear spring beyond (the exact
force law of a massless gear output with free play b in series with the spring). The
load-dependent friction μ |τ_fl| of Eq. 3 (``FrictionParams.load_coefficient``) is the
rotor's ``frictionloss`` updated by :class:`~rh2_sim.plant.plant.Plant` before every physics
step; the element carries the constant C_t.

The constant ΔC_t of Eq. 6 is not an element: :class:`~rh2_sim.plant.plant.Plant` applies
it as a generalized force on the rotor (``qfrc_applied``), which costs nothing per step where
a constant-bias actuator cost ≈ 15 % of the fixture's step (measured, docs/plant.md).

MuJoCo's ``frictionloss`` is a soft constraint: below breakaway the joint creeps slowly; the
plant tests bound the creep.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from rh2_sim.errors import ParameterError
from rh2_sim.params import ActuatorParams, BusParams
from rh2_sim.params.thermal import ThermalConditions
from rh2_sim.plant.motor_map import MotorMap
from rh2_sim.plant.thermal import DriveThermal, mujoco_thermal

__all__ = ["DriveElements", "add_joint_drive", "delay_steps", "MAX_HISTORY_S"]

MAX_HISTORY_S = 1.0
"""Longest delay (plus jitter) the MuJoCo history buffers are sized for [s]: a buffer holds
one sample per physics step, so longer delays would cost memory for no plausible bus."""

_ROTOR_MASS_KG = 1e-9
_ROTOR_INERTIA_KG_M2 = 1e-12
"""The rotor body is massless in practice: J_m is the hinge's armature."""
_FRICTION_TIMECONST_STEPS = 2
_FRICTION_SOLIMP = (0.999, 0.9999, 0.001, 0.5, 2.0)
"""MuJoCo's frictionloss is a soft constraint: under a steady torque below breakaway the
shaft creeps. With the default impedance a nominal motor at 80 % of breakaway creeps
2.5 rad/s (motor side); the stiffest stable time constant (2 physics steps) and d → 0.9999
cut that to 2.6e-4 rad/s (2.6e-6 rad/s at the joint), without changing sliding friction."""


@dataclass(frozen=True)
class DriveElements:
    """Names of the MuJoCo elements of one joint drive."""

    joint: str
    link_joint: str
    rotor_joint: str
    spring_tendon: str
    motor_actuator: str
    link_sensor: str
    motor_sensor: str
    closed_loop: bool
    motor_map: MotorMap
    sensor_delay_steps: int
    """T_sc in physics steps; 0 means the encoder reads the current state."""
    coulomb_asymmetry_nm: float
    """ΔC_t [N·m, motor side]: the rotor feels the constant torque −ΔC_t (Eq. 6), applied by
    :class:`~rh2_sim.plant.plant.Plant`."""
    link_encoder_step_rad: float = 0.0
    """Δ_l = 2π / counts of the absolute link encoder [rad]; 0: ideal
    (:mod:`rh2_sim.params.encoder`)."""
    motor_encoder_step_rad: float = 0.0
    """Δ_m of the motor encoder the driver's position loop reads [rad, motor side]; 0:
    ideal. When > 0 the actuator carries no MuJoCo control delay: the plant feeds the
    driver the command in effect at every physics step itself (:meth:`Plant.step`)."""
    load_friction_coefficient: float = 0.0
    """μ of Eq. 3 [-], joint side: :class:`~rh2_sim.plant.plant.Plant` sets the rotor's
    Coulomb friction to C_t + μ |τ_fl| / (α_m N) before each physics step."""
    torque_transfer: float = 1.0
    """α_m [-], for the motor-side reflection of μ |τ_fl|."""
    thermal: DriveThermal | None = None
    """The winding-temperature model (:mod:`rh2_sim.plant.thermal`); ``None``: off."""


def delay_steps(field: str, delay_s: float, timestep_s: float) -> int:
    """``delay_s`` as a whole number of physics steps; raise if it is not one."""
    k = round(delay_s / timestep_s)
    if abs(k * timestep_s - delay_s) > 1e-9 * max(timestep_s, delay_s):
        raise ParameterError(
            field, delay_s, f"a multiple of the physics step {timestep_s:g} s"
        )
    return int(k)


def add_joint_drive(
    spec: mujoco.MjSpec,
    parent: mujoco.MjsBody,
    link_joint: str,
    params: ActuatorParams,
    bus: BusParams,
    *,
    pos: tuple[float, float, float] | np.ndarray = (0.0, 0.0, 0.0),
    axis: tuple[float, float, float] | np.ndarray = (0.0, 0.0, 1.0),
    design: ActuatorParams | None = None,
    closed_loop: bool = True,
    thermal: ThermalConditions | None = None,
) -> DriveElements:
    """Add the drive of hinge ``link_joint`` to ``spec``.

    Args:
        spec: the model being built; its ``option.timestep`` must divide T_sc and T_ca.
        parent: body that carries the motor (the parent of the link's body).
        link_joint: name of the existing link hinge θ_l driven through the spring.
        params: the actual actuator (the plant).
        bus: delays T_sc (encoder sensor) and T_ca (driver controls).
        pos: rotor position in ``parent``'s frame [m] (cosmetic: the rotor is massless).
        axis: rotor hinge axis in ``parent``'s frame, parallel to the link hinge.
        design: the parameters the driver's gains were designed for (default: ``params``).
        closed_loop: the driver's Siciliano loop with inputs ``(pos, vel, ff)`` [motor rad,
            rad/s, N·m]; ``False`` gives a raw terminal-voltage input instead [MuJoCo V].
        thermal: the run's thermal conditions: the dcmotor gets its winding-temperature
            state (R(T) in its electrics, :mod:`rh2_sim.plant.thermal`) from
            ``params.motor.thermal``; ``None`` (the default): no thermal state.
    """
    dt = spec.option.timestep
    n_sc = delay_steps("bus.sensor_delay_s", bus.sensor_delay_s, dt)
    n_ca = delay_steps("bus.actuator_delay_s", bus.actuator_delay_s, dt)
    n_jitter = delay_steps("faults.sensor_jitter_s", bus.faults.sensor_jitter_s, dt)
    for field, value in (("bus.sensor_delay_s", bus.sensor_delay_s + bus.faults.sensor_jitter_s),
                         ("bus.actuator_delay_s", bus.actuator_delay_s)):
        if value > MAX_HISTORY_S:
            raise ParameterError(field, value, f"a delay (with jitter) <= {MAX_HISTORY_S:g} s, "
                                               f"the length of the history buffer")
    gear, fr, motor = params.gear, params.friction, params.motor
    mmap = MotorMap.build(params, design)
    name = link_joint
    drive_thermal = None
    if thermal is not None:
        if motor.thermal is None:
            raise ParameterError(f"{name}.motor.thermal", None,
                                 "the motor's thermal data ([thermal.<motor>] in the "
                                 "actuator file) when the thermal model is on")
        thermal.check_limit(f"{name}.motor.thermal", motor.thermal)
        drive_thermal = DriveThermal(motor.thermal, thermal)

    rotor = parent.add_body(name=f"{name}_rotor", pos=list(pos))
    rotor.explicitinertial = True
    rotor.mass = _ROTOR_MASS_KG
    rotor.ipos = [0.0, 0.0, 0.0]  # an unset ipos drops the inertial from spec.to_xml()
    rotor.inertia = [_ROTOR_INERTIA_KG_M2] * 3
    rotor.add_joint(
        name=f"{name}_rotor",
        type=mujoco.mjtJoint.mjJNT_HINGE,
        axis=list(axis),
        armature=motor.rotor_inertia_kg_m2,
        damping=fr.motor_viscous_nm_s_per_rad(gear.ratio, gear.torque_transfer),
        frictionloss=fr.coulomb_nm,
        solref_friction=[_FRICTION_TIMECONST_STEPS * dt, 1.0],
        solimp_friction=list(_FRICTION_SOLIMP),
    )

    tendon = spec.add_tendon(
        name=f"{name}_spring",
        stiffness=params.stiffness_nm_per_rad,
        springlength=[-0.5 * params.backlash_rad, 0.5 * params.backlash_rad]
        if params.backlash_rad > 0 else [0.0, 0.0],
    )
    tendon.wrap_joint(f"{name}_rotor", 1.0 / gear.ratio)
    tendon.wrap_joint(link_joint, -1.0)

    limits = []
    if motor.current_limit_a > 0:
        limits.append(gear.torque_transfer * motor.torque_constant_nm_per_a * motor.current_limit_a)
    if params.torque_limit_nm > 0:
        limits.append(params.torque_limit_nm / gear.ratio)
    act = spec.add_actuator(
        name=f"{name}_motor",
        trntype=mujoco.mjtTrn.mjTRN_JOINT,
        target=f"{name}_rotor",
    )
    if closed_loop:
        stall_torque = mmap.motor_constant * mmap.voltage_limit / motor.resistance_ohm
        i_max = stall_torque / mmap.ki if mmap.ki > 0 else 0.0
        controller = [mmap.kp, mmap.ki, mmap.kd, 0.0, i_max, mmap.voltage_limit]
        ctrlspec = int(mujoco.mjtCtrlInput.mjINPUT_POS | mujoco.mjtCtrlInput.mjINPUT_VEL
                       | mujoco.mjtCtrlInput.mjINPUT_FF)
    else:
        controller = [0.0] * 6
        ctrlspec = int(mujoco.mjtCtrlInput.mjINPUT_VOLTAGE)
    act.set_to_dcmotor(
        motorconst=[mmap.motor_constant, mmap.motor_constant],
        resistance=motor.resistance_ohm,
        saturation=[min(limits) if limits else 0.0, 0.0, 0.0],
        inductance=[motor.inductance_h, 0.0],
        controller=controller,
        ctrlspec=ctrlspec,
        **({} if drive_thermal is None else
           {"thermal": mujoco_thermal(drive_thermal.params, drive_thermal.conditions,
                                      mmap.scale)}),
    )
    if n_ca > 0 and not params.encoder.motor_counts_per_rev:
        act.nsample = n_ca
        act.delay = n_ca * dt

    link_sensor = spec.add_sensor(
        name=f"{name}_link_pos",
        type=mujoco.mjtSensor.mjSENS_JOINTPOS,
        objtype=mujoco.mjtObj.mjOBJ_JOINT,
        objname=link_joint,
    )
    # After mj_step the sensors hold the values computed at the step's start (t − dt), so a
    # buffer delay of n_sc − 1 steps yields θ_l(t − T_sc) at tick t; T_sc = 0 reads qpos.
    # Jitter reads older samples from the same buffer at the tick (mj_readSensor), so it
    # must then hold n_sc + jitter samples.
    n_buffer = n_sc + n_jitter if n_jitter > 0 else n_sc - 1
    if n_buffer > 0:
        link_sensor.nsample = n_buffer
    if n_sc > 1:
        link_sensor.delay = (n_sc - 1) * dt
    spec.add_sensor(
        name=f"{name}_motor_pos",
        type=mujoco.mjtSensor.mjSENS_JOINTPOS,
        objtype=mujoco.mjtObj.mjOBJ_JOINT,
        objname=f"{name}_rotor",
    )
    return DriveElements(
        joint=name,
        link_joint=link_joint,
        rotor_joint=f"{name}_rotor",
        spring_tendon=f"{name}_spring",
        motor_actuator=f"{name}_motor",
        link_sensor=f"{name}_link_pos",
        motor_sensor=f"{name}_motor_pos",
        closed_loop=closed_loop,
        motor_map=mmap,
        sensor_delay_steps=n_sc,
        coulomb_asymmetry_nm=fr.coulomb_asymmetry_nm,
        link_encoder_step_rad=params.encoder.link_resolution_rad,
        motor_encoder_step_rad=params.encoder.motor_resolution_rad,
        load_friction_coefficient=fr.load_coefficient,
        torque_transfer=gear.torque_transfer,
        thermal=drive_thermal,
    )
