"""Faults the real robot's bus and encoders have (beyond the paper)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rh2_sim.errors import ParameterError
from rh2_sim.params.validation import check_nonnegative, check_range

__all__ = ["BusFaults"]


@dataclass(frozen=True)
class BusFaults:
    """Frame loss, delay jitter and encoder outages on the CAN bus.

    Exact semantics (:mod:`rh2_sim.bus`): at each tick and for each joint independently, the
    sensor frame is lost with probability ``sensor_frame_loss``; the extra sensor delay is
    drawn uniformly among the whole physics steps in ``[0, sensor_jitter_s]``; the command
    frame is lost with probability ``command_frame_loss`` (the driver keeps the previous
    command). During an encoder outage the absolute encoder delivers no valid sample (a
    frozen or dropped-out encoder is flagged stale by its status bits). Where a sample is
    invalid the controller holds its last valid input; the recording marks every such tick.
    Draws come from their own seeded generator, so faults never change the encoder noise.
    A walk's IMU and ankle F/T frames get the same frame loss and jitter, drawn per tick and
    frame from another generator (:class:`rh2_sim.simulation.sensors.SensorFrameFaults`).
    """

    sensor_frame_loss: float = 0.0
    """Probability that one sensor → controller frame is lost [-], in [0, 1)."""
    command_frame_loss: float = 0.0
    """Probability that one controller → driver frame is lost [-], in [0, 1)."""
    sensor_jitter_s: float = 0.0
    """Largest extra sensor delay [s]; 0: none. Must be a whole number of physics steps."""
    encoder_outages_s: tuple[tuple[float, float], ...] = ()
    """Windows (start [s], duration [s]) during which the absolute encoder is out."""
    encoder_outage_joints: tuple[int, ...] = ()
    """Joint columns (plant layout) whose encoders the outages hit; empty: every joint."""

    def __post_init__(self) -> None:
        check_range("faults.sensor_frame_loss", self.sensor_frame_loss, 0.0, 0.999)
        check_range("faults.command_frame_loss", self.command_frame_loss, 0.0, 0.999)
        check_nonnegative("faults.sensor_jitter_s", self.sensor_jitter_s)
        try:
            outages = tuple(tuple(w) for w in self.encoder_outages_s)
        except TypeError as exc:
            raise ParameterError("faults.encoder_outages_s", self.encoder_outages_s,
                                 "pairs (start_s, duration_s)") from exc
        for w in outages:
            if len(w) != 2:
                raise ParameterError("faults.encoder_outages_s", w, "pairs (start_s, duration_s)")
            check_nonnegative("faults.encoder_outages_s start", w[0])
            check_nonnegative("faults.encoder_outages_s duration", w[1])
        object.__setattr__(self, "encoder_outages_s", outages)
        joints = tuple(self.encoder_outage_joints)
        for j in joints:
            if isinstance(j, bool) or not isinstance(j, int) or j < 0:
                raise ParameterError("faults.encoder_outage_joints", j,
                                     "joint column indices (integers >= 0)")
        object.__setattr__(self, "encoder_outage_joints", joints)

    @property
    def any(self) -> bool:
        """True if any fault is configured."""
        return bool(self.sensor_frame_loss or self.command_frame_loss or self.sensor_jitter_s
                    or self.encoder_outages_s)

    def encoder_out(self, t_s: float) -> bool:
        """True while an encoder outage covers ``t_s`` (on the joints it hits)."""
        return any(start <= t_s < start + dur for start, dur in self.encoder_outages_s)

    def encoder_out_mask(self, t_s: float, n_joint: int) -> np.ndarray:
        """Boolean (n_joint,): True for the joints whose encoder is out at ``t_s``."""
        self.check_joints(n_joint)
        mask = np.zeros(n_joint, dtype=bool)
        if self.encoder_out(t_s):
            mask[list(self.encoder_outage_joints) or slice(None)] = True
        return mask

    def check_joints(self, n_joint: int) -> None:
        """Raise unless every outage joint column exists in a plant of ``n_joint`` joints."""
        if self.encoder_outage_joints and max(self.encoder_outage_joints) >= n_joint:
            raise ParameterError("faults.encoder_outage_joints", self.encoder_outage_joints,
                                 f"column indices < {n_joint} (the plant's joints)")
