"""``pidff``: HL-PID plus the inverse of an identified second-order model (Sec. 4.3)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rh2_sim.control.base import Observation
from rh2_sim.control.hlpid import PID_BOUNDS, HlpidController, HlpidGains
from rh2_sim.control.identification import SecondOrderModel
from rh2_sim.control.spec import ControllerSpec

__all__ = ["PidffGains", "PidffController", "SPEC"]


@dataclass(frozen=True)
class PidffGains(HlpidGains):
    """Same fields as :class:`HlpidGains`; the driver feedforward defaults to the set-point's
    own derivatives (v ≈ θ_d (1 − a1 ω²) departs from θ_d above the antiresonance)."""

    setpoint_rate: str = "setpoint"
    """Driver feedforward: ``"reference"`` or ``"setpoint"`` (default)."""


class PidffController(HlpidController):
    """``v = a1 θ̈_d + a2 θ̇_d + a3 θ_d + PID(e)`` (Eq. 13–15, Eq. 14 read as
    docs/paper-readings.md §6).

    The feedforward uses the reference at the actuation instant t + T_ca, advanced by the
    model's input delay d with a second-order Taylor step (the reference's jerk is not
    known): ``θ_d(t + T_ca + d) ≈ θ_d + d θ̇_d + d²/2 θ̈_d``, ``θ̇_d(…) ≈ θ̇_d + d θ̈_d``.
    ``model`` defaults to :meth:`SecondOrderModel.nominal`.
    """

    name = "pidff"
    gains_cls = PidffGains

    def __init__(self, gains: PidffGains | None = None, model: SecondOrderModel | None = None):
        super().__init__(gains)
        self.model = SecondOrderModel.nominal() if model is None else model

    def feedforward(self, obs: Observation) -> np.ndarray:
        """``a1 θ̈_d + a2 θ̇_d + a3 θ_d`` at t + T_ca + d [rad]."""
        ref, d = obs.ref_actuated, self.model.input_delay_s
        pos = ref.position_rad + d * ref.velocity_rad_s + 0.5 * d * d * ref.acceleration_rad_s2
        vel = ref.velocity_rad_s + d * ref.acceleration_rad_s2
        v_ff = self.model.feedforward(pos, vel, ref.acceleration_rad_s2)
        return np.broadcast_to(v_ff, self._shape).astype(float)


SPEC = ControllerSpec(
    name="pidff", controller_cls=PidffController, gains_cls=PidffGains, color="tab:green",
    description="HL-PID plus the inverse of the identified second-order joint model "
                "(paper Sec. 4.3)",
    tuning_bounds=PID_BOUNDS, uses_model=True)
