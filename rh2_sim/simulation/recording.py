"""What a closed-loop run records, tick by tick."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, fields
from pathlib import Path

import numpy as np

from rh2_sim.npz_header import ArraySpec, save_npz

__all__ = ["Recording", "RECORDING_ARRAYS"]

_AXES = ("tick", "controller", "joint")
RECORDING_ARRAYS: dict[str, ArraySpec] = {
    "time_s": ArraySpec("s", ("tick",), "time of the control tick"),
    "reference_rad": ArraySpec("rad", _AXES, "reference θ_d(t) at the tick"),
    "link_rad": ArraySpec("rad", _AXES, "true link angle θ_l(t)"),
    "encoder_rad": ArraySpec("rad", _AXES, "what the controller received: θ_l(t − T_sc) + "
                                           "encoder noise"),
    "motor_rad": ArraySpec("rad", _AXES, "motor angle seen at the joint θ_m(t)/N"),
    "setpoint_rad": ArraySpec("rad", _AXES, "set-point v sent to the driver at the tick"),
    "current_a": ArraySpec("A", _AXES, "armature current i"),
    "voltage_modulation": ArraySpec("1", _AXES, "driver voltage modulation u_m = V/E after "
                                                "the clamp"),
    "saturated": ArraySpec("bool", _AXES, "true where the driver's voltage is clamped"),
    "spring_torque_nm": ArraySpec("N·m", _AXES, "torque the joint transmits, the flexible "
                                                "torque τ_fl = c(θ_m/N − θ_l), as MuJoCo "
                                                "evaluated it for the last physics step "
                                                "before the tick (one physics step before "
                                                "the angles)"),
    "load_nm": ArraySpec("N·m", _AXES, "external load torque τ_l applied to the link by the "
                                       "test bench (0 where none)"),
    "sample_valid": ArraySpec("bool", _AXES, "false where the controller got no valid encoder "
                                             "sample and held its last valid input"),
    "command_delivered": ArraySpec("bool", _AXES, "false where the command frame was lost and "
                                                  "the driver kept the previous command"),
}
"""Unit, axes and meaning of every :class:`Recording` array (the NPZ header's ``arrays``)."""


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
    """τ_fl = c(θ_m/N − θ_l): torque the joint transmits [N·m]. MuJoCo computes tendon
    lengths before it integrates, so this is the value of the state one physics step before
    ``link_rad`` and ``motor_rad`` (the torque that acted over that step)."""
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

    def save(self, path: str | Path, *, controllers: Sequence[str], joints: Sequence[str],
             omit: Mapping[str, str] | None = None) -> Path:
        """Write the arrays to a compressed NPZ with a JSON header (:mod:`rh2_sim.npz_header`):
        units and axes from :data:`RECORDING_ARRAYS`, the ``controller`` and ``joint`` axes
        labelled ``controllers`` and ``joints``. ``omit``: array name -> why it is not
        written (the header's ``omitted``)."""
        omit = dict(omit or {})
        arrays = {f.name: getattr(self, f.name) for f in fields(self) if f.name not in omit}
        extra = {"omitted": omit}
        return save_npz(path, arrays, RECORDING_ARRAYS,
                        {"controller": controllers, "joint": joints}, extra)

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
        """Read a file written by :meth:`save`; an omitted ``load_nm`` (a walk applies no
        external load to its links) reads as zeros."""
        with np.load(path, allow_pickle=False) as z:
            arrays = {f.name: z[f.name] for f in fields(cls) if f.name in z.files}
        if "load_nm" not in arrays:
            arrays["load_nm"] = np.zeros_like(arrays["spring_torque_nm"])
        return cls(**arrays)
