"""Per-joint actuator data of the legs (``models/<robot>/actuators.toml``).

Each leg joint gets one :class:`rh2_sim.params.ActuatorParams` (the plant) and the ratings
the sizing needs: continuous and peak joint torque, and no-load speed.
``MotorParams.current_limit_a`` (the driver's clamp in the plant) is set to the motor's
``peak_current_a``. An optional ``[thermal.<motor>]`` table gives the motor's winding
thermal data (:class:`rh2_sim.params.thermal.ThermalParams`, ``MotorParams.thermal``).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from types import MappingProxyType

from rh2_sim.config import check_keys, from_dict, load_toml, table_of
from rh2_sim.errors import ConfigError, ParameterError
from rh2_sim.params import (
    ActuatorParams,
    DriveParams,
    EncoderParams,
    FrictionParams,
    GearParams,
    MotorParams,
)
from rh2_sim.params.encoder import check_counts
from rh2_sim.params.thermal import ThermalParams
from rh2_sim.params.validation import check_positive
from rh2_sim.robot.paths import ACTUATORS_PATH
from rh2_sim.robot.rh2 import LEG_JOINTS, SIDES

__all__ = ["JointActuator", "load_actuators"]


@dataclass(frozen=True)
class JointActuator:
    """One leg joint's actuator and its ratings (joint side, SI units)."""

    joint: str
    motor_name: str
    params: ActuatorParams
    motor_continuous_torque_nm: float
    """Thermal (nominal) torque of the motor [N·m], motor side."""
    gear_rated_torque_nm: float
    """Rated (continuous) output torque of the Harmonic Drive [N·m]."""

    def __post_init__(self) -> None:
        check_positive(f"{self.joint}.motor_continuous_torque_nm", self.motor_continuous_torque_nm)
        check_positive(f"{self.joint}.gear_rated_torque_nm", self.gear_rated_torque_nm)

    @property
    def _torque_per_motor_nm(self) -> float:
        return self.params.gear.ratio * self.params.gear.torque_transfer

    @property
    def continuous_torque_nm(self) -> float:
        """min(N α_m τ_cont, gear rating) [N·m]."""
        return min(self._torque_per_motor_nm * self.motor_continuous_torque_nm,
                   self.gear_rated_torque_nm)

    @property
    def peak_torque_nm(self) -> float:
        """min(N α_m K_t I_peak, gear repeated peak) [N·m]."""
        m = self.params.motor
        motor = self._torque_per_motor_nm * m.torque_constant_nm_per_a * m.current_limit_a
        return min(motor, self.params.torque_limit_nm)

    @property
    def no_load_speed_rad_s(self) -> float:
        """E |u_m|max / (K_b N) [rad/s]: the back-EMF bound on joint speed."""
        m = self.params.motor
        return m.max_voltage_v / (m.back_emf_v_s_per_rad * self.params.gear.ratio)


@dataclass(frozen=True)
class _MotorTable:
    """One ``[motor.<name>]`` table (every key required)."""

    resistance_ohm: float
    inductance_h: float
    torque_constant_nm_per_a: float
    back_emf_v_s_per_rad: float
    rotor_inertia_kg_m2: float
    supply_voltage_v: float
    continuous_torque_nm: float
    peak_current_a: float


@dataclass(frozen=True)
class _JointTable:
    """One ``[joint.<joint type>]`` table (every key required but the optional ones with a
    default)."""

    motor: str
    gear_ratio: float
    torque_transfer: float
    stiffness_nm_per_rad: float
    viscous_nm_s_per_rad: float
    coulomb_nm: float
    coulomb_asymmetry_nm: float
    gear_rated_torque_nm: float
    torque_limit_nm: float
    link_encoder_counts_per_rev: int = 0
    """Absolute link encoder counts per revolution (0 = ideal; optional key)."""
    motor_encoder_counts_per_rev: int = 0
    """Motor encoder counts per motor revolution (0 = ideal; optional key)."""
    load_friction_coefficient: float = 0.0
    """Optional: μ of Eq. 3 (FrictionParams.load_coefficient); 0 drops the term."""
    backlash_rad: float = 0.0
    """Optional: backlash b [rad, joint side] (ActuatorParams.backlash_rad); 0 = none."""


def _table(cls, data: object, name: str, path: Path, **kw):
    """``cls`` from the table ``name`` of the actuator file ``path``, strictly
    (:func:`rh2_sim.config.from_dict`); the message names the file."""
    try:
        return from_dict(cls, data, name, **kw)
    except ParameterError as exc:
        raise ParameterError(f"{path}: {exc.field}", exc.value, exc.allowed) from None
    except ConfigError as exc:
        raise ConfigError(f"{path}: {exc}") from None


def _build(where: str, cls, **kwargs):
    try:
        return cls(**kwargs)
    except ParameterError as exc:
        raise ParameterError(f"{where}: {exc.field}", exc.value, exc.allowed) from None


def load_actuators(path: str | Path = ACTUATORS_PATH) -> MappingProxyType:
    """Read ``path`` (default: RH-2's); returns a read-only mapping joint name →
    :class:`JointActuator` in the leg pipeline's order (``{side}_{joint}``, left leg first,
    hip to ankle). Raises :class:`~rh2_sim.errors.ConfigError` (naming the file, table and
    key) on any bad entry."""
    path = Path(path)
    data = load_toml(path, "actuator data")
    check_keys(data, ("drive", "motor", "joint", "thermal"), "", file=str(path))
    for key in ("drive", "motor", "joint"):
        if key not in data:
            raise ConfigError(f"{path}: missing table [{key}]")
    drive = _table(DriveParams, data["drive"], "drive", path, complete=True)
    motor_t, joint_t = (table_of(data, k) for k in ("motor", "joint"))
    motors = {name: _table(_MotorTable, t, f"motor.{name}", path) for name, t in motor_t.items()}
    thermal = _thermal_tables(data, motors, path)
    check_keys(joint_t, LEG_JOINTS, "joint", file=str(path))
    missing = [j for j in LEG_JOINTS if j not in joint_t]
    if missing:
        raise ConfigError(f"{path}: missing table [joint.{missing[0]}]")
    out = {}
    for jtype in LEG_JOINTS:
        where = f"{path} [joint.{jtype}]"
        j = _table(_JointTable, joint_t[jtype], f"joint.{jtype}", path)
        if j.motor not in motors:
            raise ConfigError(f"{where}: motor {j.motor!r} is not a [motor.*] table; "
                              f"choose one of: {', '.join(motors)}")
        mt = motors[j.motor]
        for key in ("link_encoder_counts_per_rev", "motor_encoder_counts_per_rev"):
            check_counts(f"{where} {key}", getattr(j, key))
        mwhere = f"{path} [motor.{j.motor}]"
        motor = _build(mwhere, MotorParams, current_limit_a=mt.peak_current_a,
                       resistance_ohm=mt.resistance_ohm, inductance_h=mt.inductance_h,
                       torque_constant_nm_per_a=mt.torque_constant_nm_per_a,
                       back_emf_v_s_per_rad=mt.back_emf_v_s_per_rad,
                       rotor_inertia_kg_m2=mt.rotor_inertia_kg_m2,
                       supply_voltage_v=mt.supply_voltage_v, thermal=thermal.get(j.motor))
        params = _build(where, ActuatorParams, motor=motor,
                        gear=_build(where, GearParams, ratio=j.gear_ratio,
                                    torque_transfer=j.torque_transfer),
                        friction=_build(where, FrictionParams,
                                        viscous_nm_s_per_rad=j.viscous_nm_s_per_rad,
                                        coulomb_nm=j.coulomb_nm,
                                        coulomb_asymmetry_nm=j.coulomb_asymmetry_nm,
                                        load_coefficient=j.load_friction_coefficient),
                        drive=drive, stiffness_nm_per_rad=j.stiffness_nm_per_rad,
                        torque_limit_nm=j.torque_limit_nm, backlash_rad=j.backlash_rad,
                        encoder=_build(where, EncoderParams,
                                       link_counts_per_rev=j.link_encoder_counts_per_rev,
                                       motor_counts_per_rev=j.motor_encoder_counts_per_rev))
        for side in SIDES:
            name = f"{side}_{jtype}"
            out[name] = _build(where, JointActuator, joint=name, motor_name=j.motor,
                               params=params,
                               motor_continuous_torque_nm=mt.continuous_torque_nm,
                               gear_rated_torque_nm=j.gear_rated_torque_nm)
    return MappingProxyType({f"{side}_{jtype}": out[f"{side}_{jtype}"]
                             for side in SIDES for jtype in LEG_JOINTS})


def _thermal_tables(data: dict, motors: dict, path: Path) -> dict[str, ThermalParams]:
    """The optional ``[thermal.<motor>]`` tables, each naming a ``[motor.*]`` table."""
    out = {}
    for name, table in table_of(data, "thermal").items():
        if name not in motors:
            raise ConfigError(f"{path}: [thermal.{name}] names no [motor.*] table; "
                              f"choose one of: {', '.join(motors)}")
        try:
            out[name] = from_dict(ThermalParams, table, f"thermal.{name}")
        except ParameterError as exc:  # the dataclass names its fields thermal.<key>
            key = exc.field.rsplit(".", 1)[-1]
            raise ParameterError(f"{path}: thermal.{name}.{key}", exc.value,
                                 exc.allowed) from None
        except ConfigError as exc:
            raise ConfigError(f"{path}: {exc}") from None
    return out
