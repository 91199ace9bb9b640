"""The gait of a scenario: its ``[step]``, its generated ``[walk]`` or its ``[[footsteps]]``.

:func:`scenario_gait` is the one place a scenario becomes a
:class:`~rh2_sim.planning.gait.Gait`. Timing of a walk (plan time [s]): ``[timing]
pre_roll_s`` standing, ``[timing] double_support_s`` shifting the weight onto the first
stance foot, then per footstep its single support (the swing) and, between two footsteps,
a double support; after the last touchdown ``[timing] final_double_support_s`` and
``post_roll_s``.

The generator (``[walk]``) moves a *walking frame* (x, y, heading θ) — at the start on the
ground midway between the initial soles, x forward — by (``step_length_m``,
``step_width_m``) in its own axes and turns it by ``turn_deg_per_step`` at every footstep;
footstep k lands with its foot at the frame's ±half the initial stance width (left +) and
the frame's heading. With ``steps >= 2`` the last footstep closes the stance: it lands
beside the other foot (the frame stays where the previous step left it). Explicit
footsteps (``[[footsteps]]``) give x, y [m] and yaw [deg] in the start frame.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from rh2_sim.planning.gait import Footstep, Gait, other_foot
from rh2_sim.planning.scenario import Scenario
from rh2_sim.planning.step_gait import gait_from_footsteps, step_gait

__all__ = ["scenario_gait", "walk_footholds", "DEFAULT_LIFT_HEIGHT_M"]

DEFAULT_LIFT_HEIGHT_M = 0.04
"""Swing apex of an explicit footstep that gives none [m] (``[walk]``'s default)."""


def walk_footholds(scenario: Scenario, half_width_m: float
                   ) -> list[tuple[str, float, float, float]]:
    """``(foot, x_m, y_m, yaw_rad)`` of each footstep of ``scenario``'s ``[walk]`` in the
    start frame, for an initial stance ``2 · half_width_m`` [m] wide."""
    walk = scenario.walk
    assert walk is not None
    x = y = heading = 0.0
    turn = math.radians(walk.turn_deg_per_step)
    foot = walk.first_swing_leg
    out = []
    for k in range(walk.steps):
        closing = walk.steps >= 2 and k == walk.steps - 1
        if not closing:
            c, s = math.cos(heading), math.sin(heading)
            x += c * walk.step_length_m - s * walk.step_width_m
            y += s * walk.step_length_m + c * walk.step_width_m
            heading += turn
        side = half_width_m if foot == "left" else -half_width_m
        out.append((foot, x - math.sin(heading) * side, y + math.cos(heading) * side, heading))
        foot = other_foot(foot)
    return out


def scenario_gait(scenario: Scenario, initial_soles_m: Mapping[str, np.ndarray]) -> Gait:
    """The :class:`Gait` of ``scenario`` from the soles ``initial_soles_m`` (``{foot: (3,)}``
    [m], zero yaw, on the ground): :func:`~rh2_sim.planning.step_gait.step_gait` for a
    ``[step]`` scenario, else its walk's or explicit footsteps with the module's timing."""
    if scenario.kind == "step":
        return step_gait(scenario, initial_soles_m)
    timing = scenario.timing
    left = np.asarray(initial_soles_m["left"], dtype=float)
    right = np.asarray(initial_soles_m["right"], dtype=float)
    origin = 0.5 * (left + right)
    single, double = scenario.footstep_durations_s()
    if scenario.walk is not None:
        holds = walk_footholds(scenario, 0.5 * float(left[1] - right[1]))
        lift = [scenario.walk.lift_height_m] * len(holds)
    else:
        holds = [(s.foot, s.x_m, s.y_m, math.radians(s.yaw_deg)) for s in scenario.footsteps]
        lift = [DEFAULT_LIFT_HEIGHT_M if s.lift_height_m is None else s.lift_height_m
                for s in scenario.footsteps]
    steps, t = [], timing.pre_roll_s
    for (foot, x, y, yaw), ss, ds, h in zip(holds, single, double, lift, strict=True):
        t = round(t + ds, 9)
        steps.append(Footstep(foot, (float(origin[0] + x), float(origin[1] + y),
                                     float(origin[2])), t, ss, h, float(yaw)))
        t = round(t + ss, 9)
    stand = round(t + timing.final_double_support_s, 9)
    return gait_from_footsteps(initial_soles_m, steps, timing.pre_roll_s, stand,
                               round(stand + timing.post_roll_s, 9))
