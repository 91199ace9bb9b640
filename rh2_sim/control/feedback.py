"""What every feedback controller shares: the set-point fields of its gains and the
reset/hold work of its ticks (the pattern of pink's ``Task``: the base class owns the
bookkeeping, a controller writes only its law).

:class:`SetpointGains` holds the fields every feedback gains dataclass has (driver
feedforward source, correction and absolute set-point limits) and checks them;
:class:`FeedbackController` holds the measurement hold (:class:`~rh2_sim.control.limits.
MeasurementHold`), the set-point rate estimator and the array shape, resets them, and turns
a set-point into the :class:`~rh2_sim.control.base.DriveCommand`. A subclass sets
``gains_cls``, clears its own state in :meth:`FeedbackController.reset_state` and calls
:meth:`~FeedbackController.measurement` and :meth:`~FeedbackController.command` in ``step``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from rh2_sim.control.base import DriveCommand, Observation
from rh2_sim.control.limits import (
    MeasurementHold,
    check_limit,
    check_setpoint_rate,
    drive_command,
    make_rate,
    readonly_view,
)

__all__ = ["SetpointGains", "FeedbackController"]


@dataclass(frozen=True)
class SetpointGains:
    """The set-point fields of every feedback controller's gains (angles in rad)."""

    setpoint_rate: str = "setpoint"
    """Driver feedforward: ``"reference"`` (θ̇_d, θ̈_d at t + T_ca) or ``"setpoint"``
    (estimated dv/dt, d²v/dt²; :mod:`rh2_sim.control.setpoint_rate`)."""
    correction_limit_rad: float = math.inf
    """|v − θ_d(t + T_ca)| ≤ this [rad]; inf: none."""
    position_limit_rad: float = math.inf
    """|v| ≤ this [rad]; inf: none."""

    def __post_init__(self) -> None:
        self.check()
        check_setpoint_rate(self.setpoint_rate)
        check_limit("correction_limit_rad", self.correction_limit_rad)
        check_limit("position_limit_rad", self.position_limit_rad)

    def check(self) -> None:
        """Check the controller's own fields (raise ParameterError); called first."""


class FeedbackController:
    """Base of the feedback controllers: measurement hold, set-point rate, shape.

    ``gains`` defaults to ``gains_cls()``; the hold and the rate estimator are rebuilt for
    these gains and reset with the controller.
    """

    name: str = ""
    gains_cls: ClassVar[type] = SetpointGains

    def __init__(self, gains: Any = None):
        self.gains = self.default_gains() if gains is None else gains
        self._hold = MeasurementHold()
        self._rate = make_rate(self.gains.setpoint_rate)
        self._shape: tuple[int, int] = (1, 1)

    @classmethod
    def default_gains(cls) -> Any:
        """The documented defaults (``gains_cls()``)."""
        return cls.gains_cls()

    def reset(self, shape: tuple[int, int], dt_s: float) -> None:
        """Clear the held sample, the set-point rate and the controller's own state
        (:meth:`reset_state`) for arrays of ``shape``; ticks are ``dt_s`` [s] apart."""
        self._shape = (int(shape[0]), int(shape[1]))
        self._hold.reset()
        if self._rate is not None:
            self._rate.reset(dt_s)
        self.reset_state(dt_s)

    def reset_state(self, dt_s: float) -> None:
        """Clear the controller's own state (``self._shape`` is already set)."""

    def measurement(self, obs: Observation) -> np.ndarray:
        """This tick's link position [rad] (invalid samples held), shape ``self._shape``."""
        held = self._hold(obs)  # a fresh float array
        if held.shape == self._shape:
            return held
        return np.broadcast_to(held, self._shape).astype(float)

    def reference_actuated(self, obs: Observation) -> np.ndarray:
        """θ_d(t + T_ca) [rad], shape ``self._shape``."""
        return readonly_view(obs.ref_actuated.position_rad, self._shape)

    def command(self, v: np.ndarray, obs: Observation) -> DriveCommand:
        """The drive command for set-point ``v`` [rad] with this controller's feedforward."""
        return drive_command(v, obs.ref_actuated, self._rate)
