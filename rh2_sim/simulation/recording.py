"""What a closed-loop run records, tick by tick."""

from __future__ import annotations

from dataclasses import dataclass, fields
from pathlib import Path

import numpy as np

__all__ = ["Recording"]


@dataclass(frozen=True)
class Recording:
    """Arrays sampled at every control tick: shape (n_tick,) for time, else
    (n_tick, n_sim, n_joint). Read-only."""

    time_s: np.ndarray
    reference_rad: np.ndarray
    """θ_d(t) at the tick [rad]."""
    link_rad: np.ndarray
    """True link angle θ_l(t) [rad]."""
    encoder_rad: np.ndarray
    """What the controller received: θ_l(t − T_sc) + noise [rad]."""
    motor_rad: np.ndarray
    """θ_m(t) / N: motor angle seen at the joint [rad]."""
    setpoint_rad: np.ndarray
    """Set-point v sent at the tick [rad]."""
    current_a: np.ndarray
    """Armature current i [A]."""
    voltage_modulation: np.ndarray
    """u_m = V / E of the driver at the tick (after the clamp) [-]."""
    saturated: np.ndarray
    """True where the driver's voltage is clamped at the tick."""
    spring_torque_nm: np.ndarray
    """τ_fl = c(θ_m/N − θ_l): torque the joint transmits [N·m]."""
    load_nm: np.ndarray
    """External load τ_l on the link [N·m] (0 where none)."""
    sample_valid: np.ndarray
    """False where the controller got no valid encoder sample (frame lost, encoder out) and
    held its last valid input."""
    command_delivered: np.ndarray
    """False where the command frame was lost and the driver kept the previous command."""

    def __post_init__(self) -> None:
        for f in fields(self):
            getattr(self, f.name).setflags(write=False)

    @property
    def error_rad(self) -> np.ndarray:
        """Tracking error e = θ_d − θ_l [rad]."""
        return self.reference_rad - self.link_rad

    def window(self, start_s: float, stop_s: float) -> Recording:
        """The ticks with start_s ≤ t < stop_s (small tolerance on both ends)."""
        eps = 1e-9
        keep = (self.time_s >= start_s - eps) & (self.time_s < stop_s - eps)
        return Recording(**{f.name: getattr(self, f.name)[keep] for f in fields(self)})

    def save(self, path: str | Path) -> None:
        """Write every array to a compressed NPZ file."""
        np.savez_compressed(path, **{f.name: getattr(self, f.name) for f in fields(self)})

    BOOL_FIELDS = ("saturated", "sample_valid", "command_delivered")
    """The fields of one byte per sample (the others are float64)."""

    @classmethod
    def bytes_for(cls, n_tick: float, n_channel: int) -> float:
        """Bytes a recording of ``n_tick`` ticks of ``n_channel`` joints (n_sim × n_joint)
        takes: 8 per tick for the time, 8 per float sample, 1 per boolean sample."""
        per = sum(1 if f.name in cls.BOOL_FIELDS else 8 for f in fields(cls)
                  if f.name != "time_s")
        return float(n_tick) * (8 + per * n_channel)

    @classmethod
    def load(cls, path: str | Path) -> Recording:
        with np.load(path) as z:
            return cls(**{f.name: z[f.name] for f in fields(cls)})
