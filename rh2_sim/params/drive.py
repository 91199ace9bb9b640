"""Motor-driver inner loop parameters (paper Sec. 4.1, read as docs/paper-readings.md §4)."""

from __future__ import annotations

import math
from dataclasses import dataclass

from rh2_sim.params.validation import check_nonnegative, check_positive

__all__ = ["DriveParams"]


@dataclass(frozen=True)
class DriveParams:
    """Siciliano position/velocity loop on the motor encoder, run by the driver.

    ``V = K_b dr/dt + (R_m J_m / K_t)(d²r/dt² + K_D ė + K_P e + K_I ∫e)``, ``e = r − θ_m``,
    with ``K_P = ω_n²``, ``K_D = 2 η ω_n``, ``K_I = k_i ω_n³`` (the reading of the garbled
    gains, docs/paper-readings.md §4) and r = N v the motor-side image of the set-point v.

    The paper gives neither ω_n nor η. The defaults put the loop at 40 Hz, critically
    damped, below the motor's electrical corner (R/L ≈ 590 Hz) and well above the 5 Hz
    benchmark; the driver runs at the physics rate (documented choice: real drivers close
    this loop at several kHz).
    """

    natural_frequency_hz: float = 40.0
    """Inner-loop natural frequency ω_n / 2π [Hz]."""
    damping_ratio: float = 1.0
    """Inner-loop damping ratio η [-]."""
    integral_ratio: float = 0.01
    """k_i in K_I = k_i ω_n³ [-]; 0 disables the integral action.

    Seen from the motor's velocity, the loop is the impedance K_D + K_P/s + K_I/s², whose
    real part K_D − K_I/ω² is negative (it injects energy) below √(K_I/K_D) = ω_n √(k_i/2η).
    A lightly damped link mode at ω_l is stable only if that corner lies below it:
    k_i < 2η ω_l²/ω_n² = 0.021 for the nominal joint (ω_l = √(c/J_l) = 25.8 rad/s); with
    the earlier k_i = 0.1 the driver alone made the link oscillation grow (doubling in ≈ 3 s).
    0.01 keeps a factor-2 margin."""

    def __post_init__(self) -> None:
        check_positive("drive.natural_frequency_hz", self.natural_frequency_hz)
        check_positive("drive.damping_ratio", self.damping_ratio)
        check_nonnegative("drive.integral_ratio", self.integral_ratio)

    @property
    def omega_n_rad_s(self) -> float:
        """ω_n [rad/s]."""
        return 2.0 * math.pi * self.natural_frequency_hz

    @property
    def gains(self) -> tuple[float, float, float]:
        """(K_P [1/s²], K_I [1/s³], K_D [1/s]) of the normalised loop."""
        w = self.omega_n_rad_s
        return w * w, self.integral_ratio * w**3, 2.0 * self.damping_ratio * w
