"""The leg dimensions the closed-form leg pipeline needs, read from any robot description.

The leg layout the pipeline takes (RH-2 and Talos have it): per side ``{side}_hip_yaw`` (z)
from the trunk, ``{side}_hip_roll`` straight below it, ``hip_pitch`` at the hip centre
(spherical hip), ``knee`` and ``ankle_pitch`` straight below, ``ankle_roll`` at the ankle
centre, the sole frame ``{side}_sole`` straight below the ankle; the right leg mirrors the
left in y. :func:`leg_geometry` checks it and raises
:class:`~rh2_sim.errors.ConfigError` otherwise.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rh2_sim.errors import ConfigError
from rh2_sim.robot.description import RobotDescription
from rh2_sim.robot.rh2 import LEG_JOINTS, SIDES

__all__ = ["LegGeometry", "leg_geometry"]


@dataclass(frozen=True)
class LegGeometry:
    """Leg dimensions of a description [m] (left side; the right mirrors y)."""

    hip_m: tuple[float, float, float]
    """Left hip centre (roll and pitch axes meet) in the trunk frame [m]."""
    thigh_m: float
    """Hip centre to knee, straight down [m]."""
    shank_m: float
    """Knee to ankle centre, straight down [m]."""
    ankle_to_sole_m: float
    """Ankle centre to the sole plane, straight down [m]."""
    sole_length_m: float
    """Sole length along x [m]."""

    def hip_of(self, side: str) -> np.ndarray:
        """The ``side`` hip centre in the trunk frame [m], shape (3,)."""
        x, y, z = self.hip_m
        return np.array([x, y if side == "left" else -y, z])

    @property
    def half_spacing_m(self) -> float:
        """Half the lateral distance between the hip centres [m]."""
        return self.hip_m[1]

    @property
    def hip_height_straight_m(self) -> float:
        """Trunk origin above the sole plane with straight legs [m] (the MJCF's qpos0)."""
        return -self.hip_m[2] + self.thigh_m + self.shank_m + self.ankle_to_sole_m


def leg_geometry(description: RobotDescription) -> LegGeometry:
    """The hip, thigh, shank, ankle–sole and sole length of ``description``; raises
    :class:`~rh2_sim.errors.ConfigError` unless its legs have the layout of the module doc."""
    d = description
    o = {j.name: np.array(j.origin_m) for j in d.joints}
    sole = {f.name: np.array(f.position_m) for f in d.frames}
    needed = [f"{s}_{j}" for s in SIDES for j in LEG_JOINTS]
    missing = [n for n in needed if n not in o] + [f"{s}_sole" for s in SIDES
                                                   if f"{s}_sole" not in sole]
    if missing:
        raise ConfigError(f"{d.name}: the leg pipeline needs the joints and frames "
                          f"{', '.join(missing)}")
    zero = np.zeros(3)
    for side in SIDES:
        vertical = [o[f"{side}_hip_roll"], o[f"{side}_knee"], o[f"{side}_ankle_pitch"],
                    sole[f"{side}_sole"]]
        spherical = [o[f"{side}_hip_pitch"], o[f"{side}_ankle_roll"]]
        if (any(np.any(v[:2] != 0.0) for v in vertical)
                or any(np.any(v != zero) for v in spherical)):
            raise ConfigError(f"{d.name}: the {side} leg does not have the closed-form layout")
    left, right = o["left_hip_yaw"], o["right_hip_yaw"]
    if not np.array_equal(left * [1, -1, 1], right):
        raise ConfigError(f"{d.name}: the hips are not mirror images ({left}, {right})")
    hip = left + o["left_hip_roll"]
    return LegGeometry(tuple(hip.tolist()), float(-o["left_knee"][2]),
                       float(-o["left_ankle_pitch"][2]), float(-sole["left_sole"][2]),
                       float(d.soles[0].length_m))
