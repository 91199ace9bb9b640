"""Noise of the robot's trunk IMU and ankle force/torque sensors (a walk scenario's
``[sensors]``).

Per-sample standard deviations at the control cycle, white and Gaussian like the encoder's
(:class:`rh2_sim.params.BusParams`). The defaults are typical datasheet values, converted
from a noise density ρ to a per-sample σ = ρ·√B over the bandwidth B = f_cycle / 2 (the
Nyquist band of the 2.4 ms cycle, 208 Hz): gyro ρ ≈ 0.005 °/s/√Hz (MEMS tactical IMUs such
as the BMI088 or ADIS16470 class) → 1.3e-3 rad/s; accelerometer ρ ≈ 100 µg/√Hz → 0.014 m/s²;
an attitude estimate's orientation error of about 0.2° RMS; a 6-axis F/T sensor's
resolution-level noise of about 0.5 N and 0.02 N·m (ATI Mini58 / Robotiq FT-300 class).
"""

from __future__ import annotations

from dataclasses import dataclass

from rh2_sim.params.validation import check_nonnegative

__all__ = ["SensorNoise"]


@dataclass(frozen=True)
class SensorNoise:
    """Standard deviations of the additive Gaussian noise on each sensor sample."""

    orientation_noise_rad: float = 3.5e-3
    """IMU orientation: a random rotation of this RMS angle per axis [rad] (≈ 0.2°)."""
    gyro_noise_rad_s: float = 1.3e-3
    """IMU angular velocity, per axis [rad/s]."""
    accelerometer_noise_m_s2: float = 0.014
    """IMU specific force, per axis [m/s²]."""
    force_noise_n: float = 0.5
    """Ankle force, per axis [N]."""
    torque_noise_nm: float = 0.02
    """Ankle torque, per axis [N·m]."""

    def __post_init__(self) -> None:
        for name in ("orientation_noise_rad", "gyro_noise_rad_s", "accelerometer_noise_m_s2",
                     "force_noise_n", "torque_noise_nm"):
            check_nonnegative(f"sensors.{name}", getattr(self, name))

    @property
    def noise_free(self) -> bool:
        return self == SensorNoise(0.0, 0.0, 0.0, 0.0, 0.0)
