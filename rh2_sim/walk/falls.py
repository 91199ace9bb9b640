"""Did the robot fall? The first violated criterion, with its time, body and value."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from rh2_sim.errors import ParameterError
from rh2_sim.walk.bodies import BodyRecording

__all__ = ["FallCriteria", "FallReport", "detect_fall"]


@dataclass(frozen=True)
class FallCriteria:
    """Thresholds of a fall (any one is a fall)."""

    max_trunk_tilt_rad: float = np.radians(10.0)
    """Trunk z axis further than this from the vertical [rad]."""
    max_stance_slip_m: float = 0.005
    """A sole the plan keeps on the ground sliding horizontally more than this on the floor
    [m] (``a few millimetres``): its displacement, while it carries at least
    ``min_stance_force_n``, from where it was at the first such tick of that stance."""
    min_stance_force_n: float = 50.0
    """Floor normal force [N] from which a stance sole counts as standing on the floor: a
    foot still in the air after its planned touchdown (a late landing), or already
    unloaded before its planned lift-off, is not sliding; 0 counts every tick of the
    plan's stance (the detector before this threshold)."""

    def __post_init__(self) -> None:
        for name in ("max_trunk_tilt_rad", "max_stance_slip_m"):
            if not getattr(self, name) > 0:
                raise ParameterError(name, getattr(self, name), "a number > 0")
        if not self.min_stance_force_n >= 0:
            raise ParameterError("min_stance_force_n", self.min_stance_force_n,
                                 "a force >= 0 N")


@dataclass(frozen=True)
class FallReport:
    fell: bool
    time_s: float | None = None
    body: str | None = None
    quantity: str | None = None
    value: float | None = None
    limit: float | None = None
    max_trunk_tilt_deg: float = 0.0
    max_stance_slip_m: dict | None = None

    def message(self) -> str:
        if not self.fell:
            return "did not fall"
        return (f"fell at t = {self.time_s:.4f} s: {self.body} {self.quantity} = "
                f"{self.value:.4g} (limit {self.limit:.4g})")


def _slip(sole_m: np.ndarray, stance: np.ndarray, normal_force_n: np.ndarray,
          min_force_n: float) -> np.ndarray:
    """Horizontal distance [m] of a stance sole, at the ticks it carries at least
    ``min_force_n`` [N], from its position at the first such tick of that stance, shape
    (n_tick,) (0 outside stance and while it carries less)."""
    slip = np.zeros(len(sole_m))
    anchor = None
    for k in range(len(sole_m)):
        if not stance[k]:
            anchor = None
            continue
        if not normal_force_n[k] >= min_force_n:
            continue
        if anchor is None:
            anchor = sole_m[k, :2]
        slip[k] = np.hypot(*(sole_m[k, :2] - anchor))
    return slip


def detect_fall(time_s: np.ndarray, bodies: BodyRecording, stance: dict[str, np.ndarray],
                criteria: FallCriteria | None = None) -> FallReport:
    """Check every tick; report the earliest violation. ``stance[side]`` (bool, shape
    (n_tick,)) marks the ticks where the plan keeps that sole on the ground."""
    criteria = criteria or FallCriteria()
    events = []
    tilt = bodies.trunk_tilt_rad
    over = np.flatnonzero(tilt > criteria.max_trunk_tilt_rad)
    if over.size:
        k = over[0]
        events.append((k, "trunk", "tilt [rad]", tilt[k], criteria.max_trunk_tilt_rad))
    foreign = np.flatnonzero(bodies.foreign_contact_body >= 0)
    if foreign.size:
        k = foreign[0]
        b = int(bodies.foreign_contact_body[k])
        events.append((k, bodies.body_names[b - 1], "floor contact (not a sole) [-]", 1.0, 0.0))
    slips = {}
    for side in ("left", "right"):
        slip = _slip(bodies.sole_m(side), np.asarray(stance[side], dtype=bool),
                     bodies.normal_force_n(side), criteria.min_stance_force_n)
        slips[side] = float(slip.max())
        bad = np.flatnonzero(slip > criteria.max_stance_slip_m)
        if bad.size:
            k = bad[0]
            events.append((k, f"{side}_sole", "stance slip [m]", slip[k],
                           criteria.max_stance_slip_m))
    common: dict[str, Any] = dict(max_trunk_tilt_deg=float(np.degrees(tilt.max())),
                                  max_stance_slip_m=slips)
    if not events:
        return FallReport(False, **common)
    k, body, qty, value, limit = min(events, key=lambda e: e[0])
    return FallReport(True, float(time_s[k]), body, qty, float(value), float(limit), **common)
