"""The RH-2 legs: geometry, masses and joint limits (the one source of truth).

The paper gives no dimensions (its Fig. 7 only), so the numbers come from TEO, RH-2's
successor built by the same lab (docs/paper-readings.md §15): thigh 0.33 m, shank 0.30 m,
ankle-to-sole 0.12 m, hip spacing 0.29 m, about 56 kg in total. Link masses are a plausible
split of that total (motor + Harmonic Drive units ≈ 1–1.5 kg each, aluminium structure);
the trunk carries the rest (upper body, arms, batteries, computers) so that the total is
exactly ``total_mass_kg``.

Frames: x forward, y left, z up; at the zero configuration the legs are straight and every
frame is parallel to the world. The hip is spherical (yaw, roll and pitch axes meet at the
hip centre) and the ankle pitch and roll axes meet at the ankle centre. ``{side}_foot`` and
``{side}_sole`` are the same frame, at the sole centre on the sole plane: placo's
``HumanoidRobot`` plans ``{side}_foot`` on the floor, the plant uses ``{side}_sole``.
"""

from __future__ import annotations

from dataclasses import dataclass

from rh2_sim.params.validation import check_positive
from rh2_sim.robot.description import Frame, Joint, Link, RobotDescription, Sole
from rh2_sim.robot.solids import Solid

__all__ = ["Rh2Geometry", "rh2_description", "JOINT_NAMES", "SIDES", "LEG_JOINTS"]

SIDES = ("left", "right")
LEG_JOINTS = ("hip_yaw", "hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll")
JOINT_NAMES: tuple[str, ...] = tuple(f"{s}_{j}" for s in SIDES for j in LEG_JOINTS)
"""The 12 leg joints, left leg first, hip to ankle."""

_X, _Y, _Z = (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)
_METAL = (0.62, 0.64, 0.68, 1.0)
_MOTOR = (0.25, 0.27, 0.30, 1.0)
_TRUNK = (0.80, 0.45, 0.20, 1.0)
_SOLE = (0.15, 0.15, 0.15, 1.0)

# Joint limits [rad] of the left leg; the right leg mirrors roll and yaw (sign flip of y).
# Pitch: negative hip pitch swings the leg forward, positive knee bends it (foot backwards).
_LIMITS_LEFT = {
    "hip_yaw": (-0.8, 0.8),
    "hip_roll": (-0.4, 0.8),
    "hip_pitch": (-1.6, 0.6),
    "knee": (0.0, 2.2),
    "ankle_pitch": (-1.0, 0.8),
    "ankle_roll": (-0.5, 0.5),
}
_AXES = {"hip_yaw": _Z, "hip_roll": _X, "hip_pitch": _Y, "knee": _Y,
         "ankle_pitch": _Y, "ankle_roll": _X}


@dataclass(frozen=True)
class Rh2Geometry:
    """Dimensions [m] and masses [kg] of the RH-2 model (TEO-like, see module doc)."""

    hip_spacing_m: float = 0.29
    """Lateral distance between the two hip centres."""
    trunk_to_hip_yaw_m: float = 0.05
    """Trunk origin (pelvis centre) to the hip-yaw joint, downwards."""
    hip_yaw_to_hip_m: float = 0.08
    """Hip-yaw joint to the hip centre (roll/pitch), downwards, along the yaw axis."""
    thigh_m: float = 0.33
    shank_m: float = 0.30
    ankle_to_sole_m: float = 0.12
    sole_length_m: float = 0.22
    sole_width_m: float = 0.12
    sole_thickness_m: float = 0.02
    total_mass_kg: float = 56.0
    hip_yaw_link_kg: float = 1.2
    """Hip-roll drive unit (moved by hip yaw)."""
    hip_roll_link_kg: float = 1.5
    """Hip-pitch drive unit (moved by hip roll)."""
    thigh_kg: float = 4.5
    """Thigh structure and knee drive."""
    shank_kg: float = 3.2
    """Shank structure and the two ankle drives."""
    ankle_link_kg: float = 0.5
    """Ankle cross (between pitch and roll)."""
    foot_kg: float = 1.5
    """Foot plate, force sensor and sole."""
    hip_yaw_drive_kg: float = 0.8
    """Hip-yaw drive unit, fixed to the trunk (one per leg)."""
    pelvis_kg: float = 6.0
    """Pelvis structure; the upper body takes whatever mass is left."""

    def __post_init__(self) -> None:
        for name, value in vars(self).items():
            check_positive(f"geometry.{name}", value)
        check_positive("geometry.upper_body_kg (total minus all other parts)", self.upper_body_kg)

    @property
    def leg_kg(self) -> float:
        return (self.hip_yaw_link_kg + self.hip_roll_link_kg + self.thigh_kg + self.shank_kg
                + self.ankle_link_kg + self.foot_kg)

    @property
    def upper_body_kg(self) -> float:
        """Mass of the torso box: total minus legs, hip-yaw drives and pelvis [kg]."""
        return (self.total_mass_kg - 2.0 * self.leg_kg - 2.0 * self.hip_yaw_drive_kg
                - self.pelvis_kg)

    @property
    def leg_length_m(self) -> float:
        """Hip centre to sole, straight leg [m]."""
        return self.thigh_m + self.shank_m + self.ankle_to_sole_m

    @property
    def hip_height_straight_m(self) -> float:
        """Trunk origin above the sole plane with straight legs [m]."""
        return self.trunk_to_hip_yaw_m + self.hip_yaw_to_hip_m + self.leg_length_m


def _trunk(g: Rh2Geometry) -> Link:
    # The trunk's solids stay above the hip-yaw joints (z > -trunk_to_hip_yaw_m) and the
    # pelvis box is narrower than the gap between the hip drives, so a thigh swinging
    # forward (its top never rises above the hip centre + its radius) cannot reach them.
    half = 0.5 * g.hip_spacing_m
    pelvis_h, torso_h = 0.10, 0.40
    solids = [
        Solid("box", (0.16, 0.18, pelvis_h), g.pelvis_kg, (0.0, 0.0, 0.5 * pelvis_h), rgba=_TRUNK),
        Solid("box", (0.22, 0.38, torso_h), g.upper_body_kg,
              (0.0, 0.0, pelvis_h + 0.5 * torso_h), rgba=_TRUNK),
    ]
    for y in (half, -half):
        solids.append(Solid("cylinder", (0.045, g.trunk_to_hip_yaw_m + 0.04), g.hip_yaw_drive_kg,
                            (0.0, y, 0.5 * (0.04 - g.trunk_to_hip_yaw_m)), rgba=_MOTOR))
    return Link("trunk", tuple(solids))


def _leg(g: Rh2Geometry, side: str) -> tuple[list[Link], list[Joint], list[Frame], Sole]:
    sign = 1.0 if side == "left" else -1.0
    sole_z = -g.ankle_to_sole_m
    links = {
        "hip_yaw": (f"{side}_hip_yaw_link", (
            Solid("box", (0.10, 0.07, g.hip_yaw_to_hip_m), g.hip_yaw_link_kg,
                  (0.0, 0.0, -0.5 * g.hip_yaw_to_hip_m), rgba=_MOTOR),)),
        "hip_roll": (f"{side}_hip_roll_link", (
            Solid("cylinder", (0.05, 0.11), g.hip_roll_link_kg, (0.0, 0.0, 0.0), axis="y",
                  rgba=_MOTOR),)),
        "hip_pitch": (f"{side}_thigh", (
            Solid("cylinder", (0.045, g.thigh_m), g.thigh_kg, (0.0, 0.0, -0.5 * g.thigh_m),
                  rgba=_METAL),)),
        "knee": (f"{side}_shank", (
            Solid("cylinder", (0.04, g.shank_m), g.shank_kg, (0.0, 0.0, -0.5 * g.shank_m),
                  rgba=_METAL),)),
        "ankle_pitch": (f"{side}_ankle_link", (
            Solid("box", (0.06, 0.06, 0.06), g.ankle_link_kg, rgba=_MOTOR),)),
        "ankle_roll": (f"{side}_foot_link", (
            Solid("box", (0.07, 0.06, g.ankle_to_sole_m - g.sole_thickness_m - 0.03), 0.4,
                  (0.0, 0.0, 0.5 * (sole_z + g.sole_thickness_m) - 0.015), rgba=_METAL),
            Solid("box", (g.sole_length_m, g.sole_width_m, g.sole_thickness_m),
                  g.foot_kg - 0.4, (0.0, 0.0, sole_z + 0.5 * g.sole_thickness_m), rgba=_SOLE),
        )),
    }
    origins = {
        "hip_yaw": (0.0, sign * 0.5 * g.hip_spacing_m, -g.trunk_to_hip_yaw_m),
        "hip_roll": (0.0, 0.0, -g.hip_yaw_to_hip_m),
        "hip_pitch": (0.0, 0.0, 0.0),
        "knee": (0.0, 0.0, -g.thigh_m),
        "ankle_pitch": (0.0, 0.0, -g.shank_m),
        "ankle_roll": (0.0, 0.0, 0.0),
    }
    out_links, joints, parent = [], [], "trunk"
    for j in LEG_JOINTS:
        lo, hi = _LIMITS_LEFT[j]
        if side == "right" and j in ("hip_yaw", "hip_roll", "ankle_roll"):
            lo, hi = -hi, -lo
        name, solids = links[j]
        out_links.append(Link(name, solids))
        joints.append(Joint(f"{side}_{j}", parent, name, origins[j], _AXES[j], lo, hi))
        parent = name
    sole_c = (0.0, 0.0, sole_z)
    frames = [Frame(f"{side}_foot", parent, sole_c), Frame(f"{side}_sole", parent, sole_c)]
    sole = Sole(f"{side}_sole", parent, sole_c, g.sole_length_m, g.sole_width_m,
                g.sole_thickness_m)
    return out_links, joints, frames, sole


def rh2_description(geometry: Rh2Geometry | None = None) -> RobotDescription:
    """The RH-2 legs and trunk as a :class:`RobotDescription` (joints in ``JOINT_NAMES``)."""
    g = geometry or Rh2Geometry()
    links, joints, frames, soles = [_trunk(g)], [], [], []
    for side in SIDES:
        ls, js, fs, sole = _leg(g, side)
        links += ls
        joints += js
        frames += fs
        soles.append(sole)
    return RobotDescription("rh2", "trunk", tuple(links), tuple(joints), tuple(frames),
                            tuple(soles))
