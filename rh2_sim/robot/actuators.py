"""Per-joint actuator data of the legs (``models/<robot>/actuators.toml``).

Each leg joint gets one :class:`rh2_sim.params.ActuatorParams` (the plant) and the ratings
the sizing needs: continuous and peak joint torque, and no-load speed.
``MotorParams.current_limit_a`` (the driver's clamp in the plant) is set to the motor's
``peak_current_a``.
"""

from __future__ import annotations

import tomllib
from dataclasses import dataclass
from pathlib import Path
from types import MappingProxyType

from rh2_sim.errors import ConfigError, ParameterError, did_you_mean
from rh2_sim.params import ActuatorParams, DriveParams, FrictionParams, GearParams, MotorParams
from rh2_sim.params.validation import check_positive
from rh2_sim.robot.paths import ACTUATORS_PATH
from rh2_sim.robot.rh2 import LEG_JOINTS, SIDES

__all__ = ["JointActuator", "load_actuators"]

_MOTOR_KEYS = ("resistance_ohm", "inductance_h", "torque_constant_nm_per_a",
               "back_emf_v_s_per_rad", "rotor_inertia_kg_m2", "supply_voltage_v",
               "continuous_torque_nm", "peak_current_a")
_JOINT_KEYS = ("motor", "gear_ratio", "torque_transfer", "stiffness_nm_per_rad",
               "viscous_nm_s_per_rad", "coulomb_nm", "coulomb_asymmetry_nm",
               "gear_rated_torque_nm", "torque_limit_nm")
_DRIVE_KEYS = ("natural_frequency_hz", "damping_ratio", "integral_ratio")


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


def _table(data: dict, key: str, where: str) -> dict:
    value = data.get(key)
    if not isinstance(value, dict):
        raise ConfigError(f"{where}: missing table [{key}]")
    return value


def _check_keys(table: dict, allowed: tuple[str, ...], where: str) -> None:
    for key in table:
        if key not in allowed:
            raise ConfigError(f"{where}: unknown key {key!r}{did_you_mean(key, allowed)}; "
                              f"choose one of: {', '.join(allowed)}")
    for key in allowed:
        if key not in table:
            raise ConfigError(f"{where}: missing key {key!r}")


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
    try:
        data = tomllib.loads(path.read_text())
    except (OSError, tomllib.TOMLDecodeError) as exc:
        raise ConfigError(f"cannot read actuator data {path}: {exc}") from None
    if data.get("schema") != 1:
        raise ConfigError(f"{path}: schema = {data.get('schema')!r}; this loader reads 1")
    drive_t = _table(data, "drive", str(path))
    _check_keys(drive_t, _DRIVE_KEYS, f"{path} [drive]")
    drive = _build(f"{path} [drive]", DriveParams, **drive_t)
    motors = _table(data, "motor", str(path))
    joints = _table(data, "joint", str(path))
    _check_keys(joints, LEG_JOINTS, f"{path} [joint]")
    out = {}
    for jtype in LEG_JOINTS:
        where = f"{path} [joint.{jtype}]"
        j = joints[jtype]
        _check_keys(j, _JOINT_KEYS, where)
        if j["motor"] not in motors:
            raise ConfigError(f"{where}: motor {j['motor']!r} is not a [motor.*] table; "
                              f"choose one of: {', '.join(motors)}")
        mt = motors[j["motor"]]
        mwhere = f"{path} [motor.{j['motor']}]"
        _check_keys(mt, _MOTOR_KEYS, mwhere)
        motor = _build(mwhere, MotorParams, current_limit_a=mt["peak_current_a"],
                       **{k: mt[k] for k in _MOTOR_KEYS[:6]})
        params = _build(where, ActuatorParams, motor=motor,
                        gear=_build(where, GearParams, ratio=j["gear_ratio"],
                                    torque_transfer=j["torque_transfer"]),
                        friction=_build(where, FrictionParams,
                                        viscous_nm_s_per_rad=j["viscous_nm_s_per_rad"],
                                        coulomb_nm=j["coulomb_nm"],
                                        coulomb_asymmetry_nm=j["coulomb_asymmetry_nm"]),
                        drive=drive, stiffness_nm_per_rad=j["stiffness_nm_per_rad"],
                        torque_limit_nm=j["torque_limit_nm"])
        for side in SIDES:
            name = f"{side}_{jtype}"
            out[name] = _build(where, JointActuator, joint=name, motor_name=j["motor"],
                               params=params,
                               motor_continuous_torque_nm=mt["continuous_torque_nm"],
                               gear_rated_torque_nm=j["gear_rated_torque_nm"])
    return MappingProxyType({f"{side}_{jtype}": out[f"{side}_{jtype}"]
                             for side in SIDES for jtype in LEG_JOINTS})
