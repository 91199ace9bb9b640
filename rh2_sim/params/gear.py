"""Harmonic Drive transmission parameters (paper Eq. 2)."""

from __future__ import annotations

from dataclasses import dataclass

from rh2_sim.params.validation import check_positive, check_range

__all__ = ["GearParams"]


@dataclass(frozen=True)
class GearParams:
    """``dθ_t/dt = dθ_m/dt / N`` and ``τ_t = α_m N τ_m`` (Eq. 2).

    The paper gives neither value. N = 100 is a common Harmonic Drive ratio (CSF-17-100);
    α_m = 1 (no torque loss) is the natural default (docs/paper-readings.md §9).
    """

    ratio: float = 100.0
    """Gear ratio N [-] (motor turns per joint turn)."""
    torque_transfer: float = 1.0
    """Torque transfer coefficient α_m [-]: motor electromagnetic torque × α_m × N reaches
    the transmission output."""

    def __post_init__(self) -> None:
        check_positive("gear.ratio", self.ratio)
        check_range("gear.torque_transfer", self.torque_transfer, 1e-6, 1.0)
