"""Which feet are on the ground when, where they are, and where the swing foot goes.

Generic over a :class:`~rh2_sim.planning.gait.Gait` (any number of footsteps): a support
polygon per phase, one swing trajectory per footstep (from the foot's previous foothold to
the footstep), the sole states at any time and the nominal ZMP.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rh2_sim.planning.gait import FEET, Foothold, Gait
from rh2_sim.planning.support import SupportPolygon, sole_corners
from rh2_sim.planning.swing import SwingTrajectory, _min_jerk

__all__ = ["ContactSchedule"]


def _xy(hold: Foothold) -> np.ndarray:
    return np.asarray(hold.position_m, dtype=float)[:2]


@dataclass(frozen=True)
class ContactSchedule:
    """The contact sequence of ``gait`` for soles ``sole_length_m`` × ``sole_width_m`` [m]
    (rectangles centred on the sole frame, turned by each foothold's yaw)."""

    gait: Gait
    sole_length_m: float
    sole_width_m: float

    def phase_index(self, t_s: np.ndarray) -> np.ndarray:
        """Index into ``gait.phases`` of each time (phase k holds on [start_k, stop_k))."""
        return self.gait.phase_index(t_s)

    def _polygon(self, holds: tuple[Foothold, ...]) -> SupportPolygon:
        corners = [sole_corners(_xy(h), self.sole_length_m, self.sole_width_m, h.yaw_rad)
                   for h in holds]
        return SupportPolygon.hull_of(np.vstack(corners))

    def polygons(self) -> tuple[SupportPolygon, ...]:
        """Support polygon of each phase (hull of the soles on the ground), same order as
        ``gait.phases``."""
        return tuple(self._polygon(self.gait.support_footholds(k))
                     for k in range(len(self.gait.phases)))

    def swings(self) -> tuple[SwingTrajectory, ...]:
        """One swing per footstep, from its foot's previous foothold to the footstep."""
        out = []
        for step in self.gait.footsteps:
            start = self.gait.foothold(step.foot, step.lift_off_s)
            out.append(SwingTrajectory(start_m=np.asarray(start.position_m, dtype=float),
                                       end_m=np.asarray(step.position_m, dtype=float),
                                       lift_height_m=step.lift_height_m,
                                       t_start_s=step.lift_off_s,
                                       duration_s=step.swing_duration_s,
                                       start_yaw_rad=start.yaw_rad,
                                       end_yaw_rad=step.yaw_rad))
        return tuple(out)

    def _zmp_knots(self) -> tuple[list[float], list[np.ndarray]]:
        """Times [s] and ZMP targets [m] the nominal ZMP passes through, linear between."""
        gait = self.gait
        times: list[float] = []
        values: list[np.ndarray] = []
        for k, p in enumerate(gait.phases):
            if p.duration_s <= 0.0:
                continue  # holds no time
            holds = gait.support_footholds(k)
            if p.kind == "single_support":
                start = end = _xy(holds[0])
            else:
                middle = 0.5 * (_xy(holds[0]) + _xy(holds[1]))
                start = values[-1] if values else middle
                nxt = next((q for q in gait.phases[k + 1:] if q.duration_s > 0.0), None)
                end = (_xy(gait.foothold(nxt.stance_foot, nxt.start_s))
                       if nxt is not None and nxt.stance_foot is not None else middle)
            if not times:
                times, values = [p.start_s], [start]
            times.append(p.stop_s)
            values.append(end)
        return times, values

    def zmp_reference_m(self, t_s: np.ndarray) -> np.ndarray:
        """Nominal ZMP [m], shape (n, 2): in single support the stance sole's centre; in a
        double support it moves linearly from where the previous phase left it to the next
        stance sole (to the middle of both soles if no single support follows)."""
        t = np.atleast_1d(np.asarray(t_s, dtype=float))
        times, values = self._zmp_knots()
        knots = np.array(values)
        return np.column_stack([np.interp(t, times, knots[:, i]) for i in range(2)])

    def _footstep_at(self, foot: str, t: np.ndarray) -> tuple[list[int], np.ndarray]:
        """The indices of ``foot``'s footsteps, and for each time of ``t`` which of them
        (position in that list) the foot is on: its last lift-off at or before t, else its
        first (empty list, empty array: the foot never steps)."""
        mine = [k for k, s in enumerate(self.gait.footsteps) if s.foot == foot]
        if not mine:
            return mine, np.zeros(0, dtype=int)
        lift_off = np.array([self.gait.footsteps[k].lift_off_s for k in mine])
        which = np.clip(np.searchsorted(lift_off, t, side="right") - 1, 0, len(mine) - 1)
        return mine, which

    def sole_states(self, t_s: np.ndarray) -> dict:
        """``{foot: (pos, vel, acc)}`` of each sole at ``t_s``, each array (n, 3)
        [m, m/s, m/s²]: resting on its foothold, or on the swing of its current step."""
        t = np.atleast_1d(np.asarray(t_s, dtype=float))
        swings = self.swings()
        out = {}
        for foot in FEET:
            mine, which = self._footstep_at(foot, t)
            if not mine:
                zeros = np.zeros((t.size, 3))
                rest = np.asarray(self.gait.initial_foothold(foot).position_m, dtype=float)
                out[foot] = (np.tile(rest, (t.size, 1)), zeros, zeros.copy())
                continue
            pos, vel, acc = (np.empty((t.size, 3)) for _ in range(3))
            for i, k in enumerate(mine):
                sel = which == i
                pos[sel], vel[sel], acc[sel] = swings[k].evaluate(t[sel])
            out[foot] = (pos, vel, acc)
        return out

    def sole_yaws(self, t_s: np.ndarray) -> dict:
        """``{foot: (yaw, rate, acc)}`` of each sole at ``t_s``, each array (n,)
        [rad, rad/s, rad/s²]: its foothold's yaw at rest, interpolated during a swing."""
        t = np.atleast_1d(np.asarray(t_s, dtype=float))
        swings = self.swings()
        out = {}
        for foot in FEET:
            mine, which = self._footstep_at(foot, t)
            if not mine:
                zeros = np.zeros(t.size)
                out[foot] = (np.full(t.size, self.gait.initial_foothold(foot).yaw_rad), zeros,
                             zeros.copy())
                continue
            yaw, rate, acc = (np.empty(t.size) for _ in range(3))
            for i, k in enumerate(mine):
                sel = which == i
                yaw[sel], rate[sel], acc[sel] = swings[k].evaluate_yaw(t[sel])
            out[foot] = (yaw, rate, acc)
        return out

    def trunk_yaws(self, t_s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The trunk's heading (yaw, rate, acc), each (n,) [rad, rad/s, rad/s²] at ``t_s``:
        at the middle of every double support (and at the gait's start and end) midway
        between the two soles at rest, and between two such knots a minimum-jerk
        interpolation. So a turn's heading change is spread over the whole step cycle
        (from mid double support to mid double support: 0.9 s for 0.5 s single and 0.4 s
        double supports, a peak yaw acceleration (0.5/0.9)² ≈ 0.31 times that of a trunk
        kept midway between the soles while the swing foot turns) and the trunk's yaw
        acceleration changes sign while both feet hold it. Without a turn (every foothold
        the same yaw) it is that yaw with zero rate: the midway heading, exactly."""
        t = np.atleast_1d(np.asarray(t_s, dtype=float))
        gait = self.gait
        knots_t, knots_yaw = [], []

        def midway(at_s: float) -> float:
            return 0.5 * (gait.foothold("left", at_s).yaw_rad
                          + gait.foothold("right", at_s).yaw_rad)

        start, stop = gait.phases[0].start_s, gait.phases[-1].stop_s
        knots_t.append(start)
        knots_yaw.append(midway(start))
        for phase in gait.phases:
            if phase.kind == "double_support":
                mid = 0.5 * (phase.start_s + phase.stop_s)
                if mid > knots_t[-1]:
                    knots_t.append(mid)
                    knots_yaw.append(midway(mid))
        if stop > knots_t[-1]:
            knots_t.append(stop)
            knots_yaw.append(midway(stop))
        kt, ky = np.array(knots_t), np.array(knots_yaw)
        i = np.clip(np.searchsorted(kt, t, side="right") - 1, 0, max(kt.size - 2, 0))
        if kt.size < 2:
            return np.full(t.size, ky[0]), np.zeros(t.size), np.zeros(t.size)
        duration = kt[i + 1] - kt[i]
        tau = np.clip((t - kt[i]) / duration, 0.0, 1.0)
        moving = (t > kt[i]) & (t < kt[i + 1])
        s, ds, dds = _min_jerk(tau)
        delta = ky[i + 1] - ky[i]
        yaw = np.where(delta == 0.0, ky[i], ky[i] + s * delta)
        return yaw, ds * delta / duration * moving, dds * delta / duration**2 * moving

    def is_double_support(self, phase: int) -> bool:
        """True if phase index ``phase`` has both feet on the ground."""
        return self.gait.phases[phase].kind == "double_support"
