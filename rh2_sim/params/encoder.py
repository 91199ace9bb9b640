"""Encoder resolution of one joint: the absolute link encoder and the motor encoder.

A real encoder reports a whole number of counts. With ``n`` counts per revolution the
resolution is Δ = 2π / n and the reading of an angle θ is

    q(θ) = Δ · ⌊θ / Δ + ½⌋

(round to the nearest count, a tie rounding up: the encoder's zero is calibrated to the
middle of a count, so the quantisation error θ − q(θ) lies in (−Δ/2, Δ/2] and has zero mean
over a sweep). The bus noise is added after quantisation (:mod:`rh2_sim.bus`). ``n = 0``
means an ideal encoder: the angle is passed through unchanged (bit for bit).
The single-turn wrap of an absolute encoder is not modelled (the joints stay within ±π).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from rh2_sim.errors import ParameterError

__all__ = ["EncoderParams", "check_counts", "quantise_rad", "resolution_rad"]


def check_counts(field: str, value: object) -> int:
    """``value`` as counts per revolution: an integer >= 0 (0 = ideal); raise otherwise."""
    if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < 0:
        raise ParameterError(field, value, "a whole number of counts per revolution >= 0 "
                                           "(0 = no quantisation)")
    return int(value)


def resolution_rad(counts_per_rev: int) -> float:
    """Δ = 2π / n [rad]; 0 for an ideal encoder (n = 0)."""
    return 2.0 * math.pi / counts_per_rev if counts_per_rev else 0.0


def quantise_rad(angle_rad: np.ndarray | float, step_rad: np.ndarray | float) -> np.ndarray:
    """q(θ) = Δ ⌊θ/Δ + ½⌋ [rad] elementwise (module docstring); where Δ = 0 the angle
    itself. ``step_rad`` broadcasts against ``angle_rad``."""
    angle = np.asarray(angle_rad, dtype=float)
    step = np.asarray(step_rad, dtype=float)
    if not step.any():
        return angle
    safe = np.where(step > 0, step, 1.0)
    return np.where(step > 0, safe * np.floor(angle / safe + 0.5), angle)


@dataclass(frozen=True)
class EncoderParams:
    """Counts per revolution of a joint's two encoders (0: ideal, today's model).

    ``link_counts_per_rev``: the absolute encoder on the link that the joint controller
    reads through the bus (its own revolution). ``motor_counts_per_rev``: the motor-shaft
    encoder the driver's inner position loop uses (counts per motor revolution, edges
    included: a 500-line quadrature encoder decoded ×4 is 2000).
    """

    link_counts_per_rev: int = 0
    """Absolute link encoder counts per link revolution [-]; 0 = ideal."""
    motor_counts_per_rev: int = 0
    """Motor encoder counts per motor revolution [-]; 0 = ideal."""

    def __post_init__(self) -> None:
        for name in ("link_counts_per_rev", "motor_counts_per_rev"):
            object.__setattr__(self, name, check_counts(f"encoder.{name}", getattr(self, name)))

    @property
    def link_resolution_rad(self) -> float:
        """Δ_l = 2π / n_l [rad] (0: ideal)."""
        return resolution_rad(self.link_counts_per_rev)

    @property
    def motor_resolution_rad(self) -> float:
        """Δ_m = 2π / n_m [rad, motor side] (0: ideal)."""
        return resolution_rad(self.motor_counts_per_rev)

    @property
    def ideal(self) -> bool:
        return not (self.link_counts_per_rev or self.motor_counts_per_rev)

