"""What the package knows about one controller: :class:`ControllerSpec`.

Every controller module ends with its ``SPEC``; :mod:`rh2_sim.control.registry` registers
them, and every list of controllers (names, gains classes, tuning spaces, figure colours,
the command-line help, the name check) is read from the registry.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field, fields, is_dataclass
from types import MappingProxyType
from typing import Any

from rh2_sim.errors import ConfigError

__all__ = ["ControllerSpec"]


@dataclass(frozen=True)
class ControllerSpec:
    """One controller: how to build it and how the studies show and tune it."""

    name: str
    """Short name on the command line, in gains files and results (``"ipid"``)."""
    controller_cls: type
    """Built as ``controller_cls(gains)`` (``controller_cls(gains, model=…)`` if
    ``uses_model``); implements :class:`~rh2_sim.control.base.JointController`."""
    gains_cls: type
    """Frozen dataclass of its gains; ``gains_cls()`` are the defaults."""
    description: str
    """One line for help texts and docs."""
    color: str | None = None
    """Matplotlib colour in the figures; None: the cycle's next colour."""
    tuning_bounds: Mapping[str, tuple[float, float]] = field(default_factory=dict)
    """Gains ``rh2-sim tune`` searches, field → (low, high) > 0 (log scale); empty: the
    controller has nothing to tune."""
    uses_model: bool = False
    """The constructor takes ``model=`` (the identified second-order joint model)."""
    leg_gains: Mapping[str, Any] | None = None
    """Default table of the walk's leg-gains file (``mode``, ``default``, ``joint``) used
    when the gains file has no table for this controller; None: literal mode, defaults."""

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name.isidentifier() \
                or self.name != self.name.lower():
            raise ConfigError(f"controller name {self.name!r} is invalid; allowed: a lower-case "
                              "identifier such as 'ipid'")
        if not isinstance(self.controller_cls, type):
            raise ConfigError(f"controller {self.name!r}: controller_cls must be a class")
        if not (isinstance(self.gains_cls, type) and is_dataclass(self.gains_cls)):
            raise ConfigError(f"controller {self.name!r}: gains_cls must be a dataclass")
        if not isinstance(self.description, str) or not self.description.strip() \
                or "\n" in self.description:
            raise ConfigError(f"controller {self.name!r}: description must be one line")
        names = {f.name for f in fields(self.gains_cls)}
        for key, bounds in self.tuning_bounds.items():
            ok = isinstance(bounds, tuple) and len(bounds) == 2 and all(
                isinstance(b, int | float) and math.isfinite(b) and b > 0 for b in bounds)
            if key not in names or not ok or not bounds[0] < bounds[1]:
                raise ConfigError(f"controller {self.name!r}: tuning_bounds[{key!r}] = "
                                  f"{bounds!r} is invalid; allowed: a field of "
                                  f"{self.gains_cls.__name__} with (low, high), 0 < low < high")
        object.__setattr__(self, "tuning_bounds", MappingProxyType(dict(self.tuning_bounds)))
        if self.leg_gains is not None:
            object.__setattr__(self, "leg_gains", MappingProxyType(dict(self.leg_gains)))

    @property
    def tunable(self) -> bool:
        """True when ``rh2-sim tune`` has gains to search."""
        return bool(self.tuning_bounds)
