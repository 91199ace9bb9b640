"""Disturbances and model errors of a walk (a scenario's ``[[disturbances]]`` and
``[plant]``): what the simulated robot meets or is, that the planner and the controllers do
not know. Frozen, validated; SI units."""

from __future__ import annotations

from dataclasses import dataclass

from rh2_sim.errors import ParameterError
from rh2_sim.params.actuator import MAX_BACKLASH_RAD
from rh2_sim.params.encoder import check_counts
from rh2_sim.params.validation import (
    check_choice,
    check_finite,
    check_nonnegative,
    check_positive,
    check_range,
)

__all__ = ["Push", "PlantErrors", "DISTURBANCE_KINDS"]

DISTURBANCE_KINDS: tuple[str, ...] = ("push",)
"""Valid values of ``disturbances.kind``."""


def _vector3(field: str, value: object) -> tuple[float, float, float]:
    if not isinstance(value, list | tuple) or len(value) != 3:
        raise ParameterError(field, value, "a list of 3 finite numbers [x, y, z]")
    return tuple(check_finite(f"{field}[{i}]", v) for i, v in enumerate(value))  # type: ignore[return-value]


@dataclass(frozen=True)
class Push:
    """A constant force on one body of the simulated robot for a while (``kind = "push"``),
    applied at the body's centre of mass (MuJoCo ``xfrc_applied``) from ``start_s`` to
    ``start_s + duration_s``, both on the physics-step grid."""

    body: str = "trunk"
    """MuJoCo body of the simulated model (checked against the model by the walk)."""
    start_s: float = 0.0
    """Simulation time the push starts [s] (the clock of ``summary.json``'s times: t = 0 is
    the start of the settle, before the plan)."""
    duration_s: float = 0.1
    """How long the force acts [s] (> 0)."""
    force_n: tuple[float, float, float] = (0.0, 0.0, 0.0)
    """Force [N], world frame."""
    kind: str = "push"
    """The disturbance's kind (:data:`DISTURBANCE_KINDS`)."""

    def __post_init__(self) -> None:
        check_choice("disturbances.kind", self.kind, DISTURBANCE_KINDS)
        if not isinstance(self.body, str) or not self.body:
            raise ParameterError("disturbances.body", self.body, "a body name")
        check_nonnegative("disturbances.start_s", self.start_s)
        check_positive("disturbances.duration_s", self.duration_s)
        object.__setattr__(self, "force_n", _vector3("disturbances.force_n", self.force_n))

    @property
    def stop_s(self) -> float:
        return self.start_s + self.duration_s

    @property
    def impulse_n_s(self) -> tuple[float, float, float]:
        """F · T [N·s], world frame."""
        return tuple(f * self.duration_s for f in self.force_n)  # type: ignore[return-value]


@dataclass(frozen=True)
class PlantErrors:
    """How the simulated robot differs from the planned (nominal) one. The defaults are the
    nominal robot: the simulated model is then exactly the one without this table."""

    payload_kg: float = 0.0
    """Extra mass rigidly fixed to the trunk [kg] (a body welded to it)."""
    payload_offset_m: tuple[float, float, float] = (0.0, 0.0, 0.0)
    """Payload centre of mass in the trunk frame [m]."""
    floor_friction: float = 1.0
    """Sliding friction coefficient μ of the sole–floor contact [-] (nominal 1.0,
    :class:`rh2_sim.robot.ContactParams`)."""
    stiffness_scale: float = 1.0
    """Every joint spring's stiffness c times this [-]."""
    friction_scale: float = 1.0
    """Every drive's Coulomb and viscous friction times this [-]."""
    backlash_rad: float = 0.0
    """Backlash added to every joint's (``models/<robot>/actuators.toml``'s, 0 there
    today) [rad, joint side], at most :data:`rh2_sim.params.actuator.MAX_BACKLASH_RAD`."""
    load_friction_coefficient: float = 0.0
    """μ of Eq. 3 added to every drive's (after ``friction_scale``) [-], in [0, 1]."""
    link_encoder_counts_per_rev: int = 0
    """Absolute link encoder counts per revolution of every joint [-], replacing the
    actuator file's; 0 = each joint's own (``models/<robot>/actuators.toml``, ideal today)."""
    motor_encoder_counts_per_rev: int = 0
    """Motor encoder counts per motor revolution of every joint [-], replacing the actuator
    file's; 0 = each joint's own."""

    def __post_init__(self) -> None:
        check_range("plant.payload_kg", self.payload_kg, 0.0, 1000.0)
        object.__setattr__(self, "payload_offset_m",
                           _vector3("plant.payload_offset_m", self.payload_offset_m))
        if any(abs(v) > 2.0 for v in self.payload_offset_m):
            raise ParameterError("plant.payload_offset_m", list(self.payload_offset_m),
                                 "components in [-2, 2] m")
        check_range("plant.floor_friction", self.floor_friction, 0.0, 5.0)
        check_range("plant.stiffness_scale", self.stiffness_scale, 0.05, 20.0)
        check_range("plant.friction_scale", self.friction_scale, 0.0, 20.0)
        check_range("plant.backlash_rad", self.backlash_rad, 0.0, MAX_BACKLASH_RAD)
        check_range("plant.load_friction_coefficient", self.load_friction_coefficient, 0.0, 1.0)
        for name in ("link_encoder_counts_per_rev", "motor_encoder_counts_per_rev"):
            object.__setattr__(self, name, check_counts(f"plant.{name}", getattr(self, name)))

    @property
    def nominal(self) -> bool:
        """True when the simulated robot is the planned one."""
        return self == PlantErrors()
