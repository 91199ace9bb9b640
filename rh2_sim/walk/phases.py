"""The walk's phase windows and contacts, read from the plan's gait (no step spec needed)."""

from __future__ import annotations

import numpy as np

from rh2_sim.planning.gait import FEET, Gait

__all__ = ["phase_windows_s", "stance_masks", "swing_foot"]

_END_TOL_S = 1e-9
"""The last window reaches this far past the plan's end, so its last sample is in it."""


def phase_windows_s(gait: Gait, settle_s: float) -> dict[str, tuple[float, float]]:
    """Simulation-time windows [s] of a walk that stands ``settle_s`` before its plan:
    ``settle``, every gait phase before the maneuver by name, ``maneuver`` (from the weight
    shift onto the first stance foot to the last touchdown,
    :attr:`~rh2_sim.planning.gait.Gait.maneuver_s`), every phase after it by name. Zero-length
    windows are kept (the summary drops them)."""
    o = settle_s
    start, stop = gait.maneuver_s
    windows = {"settle": (0.0, o)}
    windows.update({p.name: (o + p.start_s, o + p.stop_s) for p in gait.phases
                    if p.stop_s <= start})
    windows["maneuver"] = (o + start, o + stop)
    windows.update({p.name: (o + p.start_s, o + p.stop_s) for p in gait.phases
                    if p.start_s >= stop})
    last = next(reversed(windows))
    windows[last] = (windows[last][0], o + gait.duration_s + _END_TOL_S)
    return windows


def stance_masks(gait: Gait, phase: np.ndarray) -> dict[str, np.ndarray]:
    """``{foot: bool array}``: is the foot on the ground at each sample of phase indices
    ``phase`` (into ``gait.phases``)."""
    return {foot: gait.on_ground(foot)[np.asarray(phase)] for foot in FEET}


def swing_foot(gait: Gait) -> str:
    """The foot whose tracking the walk reports and plots: the first stepping foot (the
    right one if the gait takes no step)."""
    feet = gait.stepping_feet
    return feet[0] if feet else "right"
