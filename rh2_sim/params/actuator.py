"""One joint's actuator: motor, gear, friction, compliance and driver."""

from __future__ import annotations

from dataclasses import dataclass, field

from rh2_sim.errors import ParameterError
from rh2_sim.params.drive import DriveParams
from rh2_sim.params.encoder import EncoderParams
from rh2_sim.params.friction import FrictionParams
from rh2_sim.params.gear import GearParams
from rh2_sim.params.motor import MotorParams
from rh2_sim.params.validation import check_nonnegative, check_positive, check_range

__all__ = ["ActuatorParams", "JointFixtureParams", "MAX_BACKLASH_RAD"]

MAX_BACKLASH_RAD = 0.1
"""Largest backlash accepted [rad] (5.7°): far beyond any gear of a humanoid joint
(Harmonic Drives ≈ 1e-4 rad, worn spur gears ≈ 1e-2 rad)."""


@dataclass(frozen=True)
class ActuatorParams:
    """Everything between the driver's set-point and the link of one joint.

    The same object parameterises the one-joint fixture and every leg joint.
    """

    motor: MotorParams = field(default_factory=MotorParams)
    gear: GearParams = field(default_factory=GearParams)
    friction: FrictionParams = field(default_factory=FrictionParams)
    drive: DriveParams = field(default_factory=DriveParams)
    stiffness_nm_per_rad: float = 200.0
    """Joint stiffness c [N·m/rad] between transmission output and link (Eq. 7)."""
    torque_limit_nm: float = 0.0
    """Joint-side peak torque limit of the transmission [N·m]; 0 disables it."""
    encoder: EncoderParams = field(default_factory=EncoderParams)
    """Counts per revolution of the link and motor encoders (default: ideal encoders)."""
    backlash_rad: float = 0.0
    """Backlash b [rad, joint side]: total free play of the transmission output. The spring
    torque is c·(δ − b/2) for δ > b/2, c·(δ + b/2) for δ < −b/2 and 0 between
    (δ = θ_m/N − θ_l); 0 (default) is the paper's backlash-free joint. At most
    :data:`MAX_BACKLASH_RAD`. docs/plant.md "Backlash"."""

    def __post_init__(self) -> None:
        for name, cls in (("motor", MotorParams), ("gear", GearParams),
                          ("friction", FrictionParams), ("drive", DriveParams),
                          ("encoder", EncoderParams)):
            if not isinstance(getattr(self, name), cls):
                raise ParameterError(name, getattr(self, name), f"a {cls.__name__}")
        check_positive("stiffness_nm_per_rad", self.stiffness_nm_per_rad)
        check_nonnegative("torque_limit_nm", self.torque_limit_nm)
        check_range("backlash_rad", self.backlash_rad, 0.0, MAX_BACKLASH_RAD)

    @property
    def reflected_rotor_inertia_kg_m2(self) -> float:
        """J_m N² [kg·m²]: the rotor inertia seen at the joint."""
        return self.motor.rotor_inertia_kg_m2 * self.gear.ratio**2


@dataclass(frozen=True)
class JointFixtureParams:
    """The paper's one-joint benchmark: an actuator driving a link of inertia J_l."""

    actuator: ActuatorParams = field(default_factory=ActuatorParams)
    link_inertia_kg_m2: float = 0.3
    """Link (joint-side) inertia J_l [kg·m²] (Table 2)."""

    def __post_init__(self) -> None:
        if not isinstance(self.actuator, ActuatorParams):
            raise ParameterError("actuator", self.actuator, "an ActuatorParams")
        check_positive("link_inertia_kg_m2", self.link_inertia_kg_m2)
