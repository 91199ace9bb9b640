"""A gait: where the feet start, the footsteps they take and the phases between them.

The one representation of "which foot is where and when" that the planner, the walk's
metrics, reports and figures and the actuator sizing read (from the plan,
:attr:`rh2_sim.planning.GaitPlan.gait`). Any number of footsteps; one foot in the air at a
time. :func:`rh2_sim.planning.step_gait.phases_for_footsteps` builds the phases of a footstep
list, :func:`rh2_sim.planning.step_gait.step_gait` the gait of a scenario's ``[step]``.

Times are plan time [s] (0 = start of the plan), positions world-frame sole-frame origins
[m], yaw about the vertical [rad]. The ground is flat; soles stay flat.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Mapping
from dataclasses import asdict, dataclass, fields

import numpy as np

from rh2_sim.errors import ConfigError, ParameterError

__all__ = ["FEET", "PHASE_KINDS", "Foothold", "Footstep", "Phase", "Gait", "other_foot"]

FEET: tuple[str, ...] = ("left", "right")
"""The two feet, in the order used everywhere (left first)."""
PHASE_KINDS: tuple[str, ...] = ("double_support", "single_support")
"""Valid values of :attr:`Phase.kind`."""
TIME_TOL_S = 1e-9
"""Two times closer than this are the same instant [s]."""


def other_foot(foot: str) -> str:
    """The foot that is not ``foot``."""
    return "right" if foot == "left" else "left"


def _check_foot(field: str, value: object) -> str:
    if value not in FEET:
        raise ParameterError(field, value, "one of " + ", ".join(FEET))
    return str(value)


def _check_real(field: str, value: object, low: float = -math.inf) -> float:
    if isinstance(value, bool) or not isinstance(value, numbers.Real) \
            or not math.isfinite(value) or value < low:
        allowed = "a finite number" + ("" if low == -math.inf else f" >= {low:g}")
        raise ParameterError(field, value, allowed)
    return float(value)


def _check_position(field: str, value: object) -> tuple[float, float, float]:
    if not isinstance(value, list | tuple | np.ndarray) or len(value) != 3:
        raise ParameterError(field, value, "three numbers (x, y, z) [m]")
    x, y, z = (_check_real(f"{field}[{i}]", v) for i, v in enumerate(value))
    return x, y, z


@dataclass(frozen=True)
class Foothold:
    """Where a sole rests: ``position_m`` (x, y, z) of the sole frame [m], ``yaw_rad``."""

    foot: str
    position_m: tuple[float, float, float]
    yaw_rad: float = 0.0

    def __post_init__(self) -> None:
        _check_foot("foothold.foot", self.foot)
        object.__setattr__(self, "position_m",
                           _check_position("foothold.position_m", self.position_m))
        object.__setattr__(self, "yaw_rad", _check_real("foothold.yaw_rad", self.yaw_rad))


@dataclass(frozen=True)
class Footstep:
    """One step of ``foot``: it lifts off its previous foothold at ``lift_off_s`` [s], swings
    for ``swing_duration_s`` [s] with an apex ``lift_height_m`` above the straight line [m]
    and lands at ``position_m`` (x, y, z) [m] with ``yaw_rad`` at :attr:`touchdown_s`."""

    foot: str
    position_m: tuple[float, float, float]
    lift_off_s: float
    swing_duration_s: float
    lift_height_m: float
    yaw_rad: float = 0.0

    def __post_init__(self) -> None:
        _check_foot("footstep.foot", self.foot)
        object.__setattr__(self, "position_m",
                           _check_position("footstep.position_m", self.position_m))
        object.__setattr__(self, "lift_off_s",
                           _check_real("footstep.lift_off_s", self.lift_off_s, 0.0))
        object.__setattr__(self, "swing_duration_s",
                           _check_real("footstep.swing_duration_s", self.swing_duration_s, 0.0))
        object.__setattr__(self, "lift_height_m",
                           _check_real("footstep.lift_height_m", self.lift_height_m, 0.0))
        object.__setattr__(self, "yaw_rad", _check_real("footstep.yaw_rad", self.yaw_rad))
        if self.swing_duration_s <= 0.0:
            raise ParameterError("footstep.swing_duration_s", self.swing_duration_s,
                                 "a number > 0 [s]")

    @property
    def touchdown_s(self) -> float:
        """When the foot lands [s]: ``lift_off_s + swing_duration_s``."""
        return self.lift_off_s + self.swing_duration_s

    @property
    def foothold(self) -> Foothold:
        """Where the foot rests after this step."""
        return Foothold(self.foot, self.position_m, self.yaw_rad)


@dataclass(frozen=True)
class Phase:
    """A time span [``start_s``, ``stop_s``) [s] with one support.

    ``kind`` ``"double_support"`` (both feet on the ground; ``stance_foot`` and
    ``swing_foot`` ``None``) or ``"single_support"`` (``swing_foot`` in the air, on its way
    to footstep ``step_index``; ``stance_foot`` the other one). ``step_index``: the footstep
    the phase swings or prepares, ``len(footsteps)`` after the last touchdown.
    """

    name: str
    start_s: float
    stop_s: float
    kind: str
    stance_foot: str | None
    swing_foot: str | None
    step_index: int

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise ParameterError("phase.name", self.name, "a non-empty name")
        where = f"phase {self.name!r}"
        if self.kind not in PHASE_KINDS:
            raise ParameterError(f"{where}.kind", self.kind, "one of " + ", ".join(PHASE_KINDS))
        object.__setattr__(self, "start_s", _check_real(f"{where}.start_s", self.start_s, 0.0))
        object.__setattr__(self, "stop_s", _check_real(f"{where}.stop_s", self.stop_s, 0.0))
        if self.stop_s < self.start_s:
            raise ParameterError(f"{where}.stop_s", self.stop_s,
                                 f"a time >= its start_s = {self.start_s:g} s")
        if isinstance(self.step_index, bool) or not isinstance(self.step_index, int) \
                or self.step_index < 0:
            raise ParameterError(f"{where}.step_index", self.step_index, "an integer >= 0")
        if self.kind == "double_support":
            if self.stance_foot is not None or self.swing_foot is not None:
                raise ParameterError(f"{where}.swing_foot", self.swing_foot,
                                     "none in double support (both feet on the ground)")
        else:
            _check_foot(f"{where}.swing_foot", self.swing_foot)
            assert self.swing_foot is not None  # _check_foot: a foot
            if self.stance_foot != other_foot(self.swing_foot):
                raise ParameterError(f"{where}.stance_foot", self.stance_foot,
                                     f"{other_foot(self.swing_foot)} (the foot not swinging)")

    @property
    def duration_s(self) -> float:
        return self.stop_s - self.start_s

    @property
    def feet_on_ground(self) -> tuple[str, ...]:
        """The feet carrying the robot in this phase, in :data:`FEET` order."""
        if self.kind == "double_support":
            return FEET
        assert self.stance_foot is not None  # __post_init__: a foot in single support
        return (self.stance_foot,)


def _close(a: float, b: float) -> bool:
    return abs(a - b) <= TIME_TOL_S


@dataclass(frozen=True)
class Gait:
    """Initial footholds (one per foot), footsteps in time order and contiguous phases.

    Checked on construction: phases cover [0, duration] without gap or overlap, names are
    unique, the first and the last phase are double supports (the plan starts and ends
    standing), every footstep has exactly one single-support phase spanning its swing (lift-off
    to touchdown) and no other phase lifts a foot.
    """

    initial_footholds: tuple[Foothold, ...]
    footsteps: tuple[Footstep, ...]
    phases: tuple[Phase, ...]

    def __post_init__(self) -> None:
        for name in ("initial_footholds", "footsteps", "phases"):
            object.__setattr__(self, name, tuple(getattr(self, name)))
        feet = [h.foot for h in self.initial_footholds]
        if sorted(feet) != sorted(FEET):
            raise ParameterError("gait.initial_footholds", feet, "one foothold per foot: "
                                 + ", ".join(FEET))
        object.__setattr__(self, "initial_footholds",
                           tuple(sorted(self.initial_footholds, key=lambda h: FEET.index(h.foot))))
        for k, (a, b) in enumerate(zip(self.footsteps, self.footsteps[1:], strict=False)):
            if b.lift_off_s < a.touchdown_s - TIME_TOL_S:
                raise ParameterError(f"footsteps[{k + 1}].lift_off_s", b.lift_off_s,
                                     f"a time >= footsteps[{k}].touchdown_s = "
                                     f"{a.touchdown_s:g} s (one foot in the air at a time)")
        self._check_phases()

    def _check_phases(self) -> None:
        ph = self.phases
        if not ph:
            raise ParameterError("gait.phases", [], "at least one phase")
        names = [p.name for p in ph]
        dup = sorted({n for n in names if names.count(n) > 1})
        if dup:
            raise ParameterError("gait.phases", dup, "unique phase names")
        if not _close(ph[0].start_s, 0.0):
            raise ParameterError(f"phase {ph[0].name!r}.start_s", ph[0].start_s, "0 s")
        for a, b in zip(ph, ph[1:], strict=False):
            if not _close(a.stop_s, b.start_s):
                raise ParameterError(f"phase {b.name!r}.start_s", b.start_s,
                                     f"the stop_s of phase {a.name!r} = {a.stop_s:g} s "
                                     "(phases are contiguous)")
        for p in (ph[0], ph[-1]):
            if p.kind != "double_support":
                raise ParameterError(f"phase {p.name!r}.kind", p.kind,
                                     "double_support (a gait starts and ends standing)")
        n = len(self.footsteps)
        swung = []
        for p in ph:
            if p.step_index > n:
                raise ParameterError(f"phase {p.name!r}.step_index", p.step_index,
                                     f"an index <= {n} (the number of footsteps)")
            if p.kind == "single_support":
                if p.step_index == n:
                    raise ParameterError(f"phase {p.name!r}.step_index", p.step_index,
                                         f"the index of a footstep (< {n})")
                step = self.footsteps[p.step_index]
                if step.foot != p.swing_foot or not (_close(step.lift_off_s, p.start_s)
                                                     and _close(step.touchdown_s, p.stop_s)):
                    raise ParameterError(
                        f"phase {p.name!r}", f"{p.swing_foot} {p.start_s:g}-{p.stop_s:g} s",
                        f"the swing of footsteps[{p.step_index}] ({step.foot} "
                        f"{step.lift_off_s:g}-{step.touchdown_s:g} s)")
                swung.append(p.step_index)
        if swung != list(range(n)):
            raise ParameterError("gait.phases", swung, f"one single support per footstep, in "
                                 f"order: {list(range(n))}")

    # -- time ---------------------------------------------------------------------------
    @property
    def duration_s(self) -> float:
        """End of the last phase [s]."""
        return self.phases[-1].stop_s

    @property
    def phase_names(self) -> tuple[str, ...]:
        return tuple(p.name for p in self.phases)

    @property
    def phase_starts_s(self) -> np.ndarray:
        """Start of each phase [s], shape (n_phase,)."""
        return np.array([p.start_s for p in self.phases])

    def phase_index(self, t_s: np.ndarray) -> np.ndarray:
        """Index of the phase holding each time (phase k holds on [start_k, stop_k), the last
        one also at its stop), shape (n,); a zero-length phase holds no time."""
        t = np.atleast_1d(np.asarray(t_s, dtype=float))
        starts = self.phase_starts_s
        return np.clip(np.searchsorted(starts, t + TIME_TOL_S, side="right") - 1, 0,
                       len(starts) - 1)

    @property
    def moving_span_s(self) -> tuple[float, float]:
        """(end of the first phase, start of the last) [s]: the span outside which the robot
        stands still (the CoM plan's horizon)."""
        return self.phases[0].stop_s, self.phases[-1].start_s

    @property
    def maneuver_s(self) -> tuple[float, float]:
        """(start of the phase before the first lift-off, last touchdown) [s]: the weight
        shift onto the first stance foot and every step; the moving span if no footstep."""
        if not self.footsteps:
            return self.moving_span_s
        first = next(k for k, p in enumerate(self.phases) if p.kind == "single_support")
        return self.phases[first - 1].start_s, self.footsteps[-1].touchdown_s

    # -- feet ---------------------------------------------------------------------------
    @property
    def stepping_feet(self) -> tuple[str, ...]:
        """Feet that take at least one footstep, in order of their first step."""
        return tuple(dict.fromkeys(s.foot for s in self.footsteps))

    def initial_foothold(self, foot: str) -> Foothold:
        return self.initial_footholds[FEET.index(foot)]

    def foothold(self, foot: str, t_s: float) -> Foothold:
        """Where ``foot`` rests, or last rested, at plan time ``t_s`` [s]: its last footstep
        landed by then, else its initial foothold."""
        landed = [s for s in self.footsteps if s.foot == foot and s.touchdown_s <= t_s
                  + TIME_TOL_S]
        return landed[-1].foothold if landed else self.initial_foothold(foot)

    def support_footholds(self, phase: int) -> tuple[Foothold, ...]:
        """The footholds carrying the robot during phase number ``phase``."""
        p = self.phases[phase]
        return tuple(self.foothold(f, p.start_s) for f in p.feet_on_ground)

    def on_ground(self, foot: str) -> np.ndarray:
        """Per phase: is ``foot`` on the ground (bool, shape (n_phase,))."""
        return np.array([foot in p.feet_on_ground for p in self.phases])

    # -- JSON ---------------------------------------------------------------------------
    def to_dict(self) -> dict:
        """Plain JSON-able dict (lists, numbers, strings, null); :meth:`from_dict` reads it."""
        return asdict(self)

    @classmethod
    def from_dict(cls, data: Mapping) -> Gait:
        """The gait of a :meth:`to_dict` dict; :class:`ConfigError` naming the bad entry."""
        def build(kind, rows, where):
            names = [f.name for f in fields(kind)]
            if not isinstance(rows, list | tuple):
                raise ConfigError(f"gait.{where} is {rows!r}; expected a list of tables")
            out = []
            for k, row in enumerate(rows):
                if not isinstance(row, Mapping) or set(row) - set(names):
                    raise ConfigError(f"gait.{where}[{k}] is {row!r}; expected the keys "
                                      + ", ".join(names))
                out.append(kind(**row))
            return tuple(out)

        if not isinstance(data, Mapping) or set(data) != {f.name for f in fields(cls)}:
            raise ConfigError(f"a gait needs exactly the keys initial_footholds, footsteps, "
                              f"phases; got {sorted(data) if isinstance(data, Mapping) else data}")
        return cls(build(Foothold, data["initial_footholds"], "initial_footholds"),
                   build(Footstep, data["footsteps"], "footsteps"),
                   build(Phase, data["phases"], "phases"))
