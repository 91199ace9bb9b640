"""Gaits from footsteps: the phases of a footstep list, and the gait of a scenario's step.

A gait generator only has to produce the footstep list (with its lift-off and touchdown
times); :func:`phases_for_footsteps` adds the phases between them. The scenario's
``[step]`` section (one step, five phases) is :func:`step_gait`.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from rh2_sim.errors import ParameterError
from rh2_sim.planning.gait import FEET, Foothold, Footstep, Gait, Phase, other_foot
from rh2_sim.planning.scenario import Scenario

__all__ = ["phases_for_footsteps", "gait_from_footsteps", "step_gait"]


def _suffix(k: int) -> str:
    return "" if k == 0 else f"_{k}"


def phases_for_footsteps(footsteps: Sequence[Footstep], shift_start_s: float,
                         stand_start_s: float, stop_s: float) -> tuple[Phase, ...]:
    """The phases of ``footsteps`` (in time order, one foot in the air at a time) [s]:

    ``pre_roll`` [0, ``shift_start_s``) standing; ``double_support`` up to the first
    lift-off (the CoM moves over the first stance foot); per footstep k its
    ``single_support`` (swing), then the ``double_support_<k+1>`` up to the next lift-off;
    after the last touchdown ``final_double_support`` up to ``stand_start_s`` (the CoM moves
    over the new support) and ``post_roll`` up to ``stop_s`` standing. Step 0's phases carry
    no suffix, step k >= 1's ``_<k>``. Zero-length pre- and post-roll are kept (they hold no
    sample).
    """
    if not footsteps:
        raise ParameterError("footsteps", [], "at least one footstep")
    first, last = footsteps[0], footsteps[-1]
    if not 0.0 <= shift_start_s <= first.lift_off_s:
        raise ParameterError("shift_start_s", shift_start_s,
                             f"a time in [0, {first.lift_off_s:g}] s (the first lift-off)")
    if not last.touchdown_s < stand_start_s <= stop_s:
        raise ParameterError("stand_start_s", stand_start_s,
                             f"a time after the last touchdown {last.touchdown_s:g} s and "
                             f"<= stop_s = {stop_s:g} s")
    n = len(footsteps)
    phases = [Phase("pre_roll", 0.0, shift_start_s, "double_support", None, None, 0),
              Phase("double_support", shift_start_s, first.lift_off_s, "double_support",
                    None, None, 0)]
    for k, step in enumerate(footsteps):
        phases.append(Phase(f"single_support{_suffix(k)}", step.lift_off_s, step.touchdown_s,
                            "single_support", other_foot(step.foot), step.foot, k))
        if k + 1 < n:
            phases.append(Phase(f"double_support{_suffix(k + 1)}", step.touchdown_s,
                                footsteps[k + 1].lift_off_s, "double_support", None, None,
                                k + 1))
    phases += [Phase("final_double_support", last.touchdown_s, stand_start_s,
                     "double_support", None, None, n),
               Phase("post_roll", stand_start_s, stop_s, "double_support", None, None, n)]
    return tuple(phases)


def _xyz(v: np.ndarray) -> tuple[float, float, float]:
    x, y, z = (float(c) for c in v)
    return x, y, z


def gait_from_footsteps(initial_soles_m: Mapping[str, np.ndarray],
                        footsteps: Sequence[Footstep], shift_start_s: float,
                        stand_start_s: float, stop_s: float) -> Gait:
    """The :class:`Gait` of ``footsteps`` from the soles ``initial_soles_m`` (``{foot: (3,)}``
    [m], zero yaw), phases by :func:`phases_for_footsteps`."""
    start = tuple(Foothold(f, _xyz(initial_soles_m[f])) for f in FEET)
    return Gait(start, tuple(footsteps),
                phases_for_footsteps(footsteps, shift_start_s, stand_start_s, stop_s))


def step_gait(scenario: Scenario, initial_soles_m: Mapping[str, np.ndarray]) -> Gait:
    """The gait of ``scenario``'s ``[step]`` and ``[timing]``: from the soles
    ``initial_soles_m`` (``{foot: (3,)}`` [m]) the swing leg moves ``stride_m`` forward
    (x) in the single support; pre-roll, double support, single support, final double
    support, post-roll as in ``[timing]``."""
    step, timing = scenario.step, scenario.timing
    start = np.asarray(initial_soles_m[step.swing_leg], dtype=float)
    land = start + np.array([step.stride_m, 0.0, 0.0])
    footstep = Footstep(step.swing_leg, _xyz(land), timing.lift_off_s,
                        timing.single_support_s, step.lift_height_m)
    return gait_from_footsteps(initial_soles_m, (footstep,), timing.pre_roll_s,
                               timing.phase_starts_s[-1], timing.duration_s)
