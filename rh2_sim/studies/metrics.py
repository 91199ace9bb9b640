"""Tracking and control-effort metrics of the single-joint benchmark (paper Table 1).

Pure numpy, arrays in, numbers out. Every function takes samples along axis 0 (time) and
reduces over it, so a recording of shape ``(n_tick, n_sim, n_joint)`` gives one value per
drive.

Control-signal spectrum. Table 1's "Control FFT mean (Hz)" cannot be a frequency (values of
0.008–0.018 Hz for a 5 Hz loop, docs/paper-readings.md §13); two readings are reported:

- :func:`control_fft_mean`: the mean of the single-sided amplitude spectrum
  ``A_0 = |X_0|/N``, ``A_k = 2|X_k|/N`` (k = 1 … ⌊N/2⌋) over all its bins, in the
  signal's units — the reading whose order of magnitude can compare with the paper's;
- :func:`spectral_centroid_hz`: ``Σ f_k A_k / Σ A_k`` over k ≥ 1 (DC excluded; lines
  below 1e-12 of the
  largest dropped as FFT round-off), in Hz — a
  "jerkiness" frequency.

A pure tone a·sin(2π f t) on an FFT bin has ``A = a`` at f and 0 elsewhere: its FFT mean is
a / (⌊N/2⌋ + 1) and its centroid is f.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

__all__ = [
    "JointMetrics",
    "amplitude_spectrum",
    "control_fft_mean",
    "joint_metrics",
    "spectral_centroid_hz",
]


_ROUNDOFF = 1e-12
"""Spectral lines below this fraction of the largest one are treated as zero."""


def amplitude_spectrum(signal: np.ndarray, dt_s: float) -> tuple[np.ndarray, np.ndarray]:
    """Single-sided amplitude spectrum along axis 0; returns ``(f_hz, A)``.

    ``f_hz`` shape (⌊N/2⌋ + 1,); ``A`` the same along axis 0, the signal's other axes kept.
    """
    x = np.asarray(signal, dtype=float)
    n = x.shape[0]
    amp = np.abs(np.fft.rfft(x, axis=0)) / n
    amp[1:] *= 2.0
    if n % 2 == 0:  # the Nyquist bin has no mirror image
        amp[-1] /= 2.0
    return np.fft.rfftfreq(n, dt_s), amp


def control_fft_mean(signal: np.ndarray, dt_s: float) -> np.ndarray:
    """Mean of the single-sided amplitude spectrum over all bins [signal units]."""
    return amplitude_spectrum(signal, dt_s)[1].mean(axis=0)


def spectral_centroid_hz(signal: np.ndarray, dt_s: float) -> np.ndarray:
    """Amplitude-weighted mean frequency of the spectrum, DC excluded [Hz] (0 if flat 0)."""
    f, amp = amplitude_spectrum(signal, dt_s)
    amp = np.where(amp > _ROUNDOFF * amp.max(axis=0), amp, 0.0)  # FFT round-off is not signal
    f = f[1:].reshape((-1,) + (1,) * (amp.ndim - 1))
    total = amp[1:].sum(axis=0)
    weighted = (f * amp[1:]).sum(axis=0)
    return np.divide(weighted, total, out=np.zeros_like(total), where=total > 0)


@dataclass(frozen=True)
class JointMetrics:
    """Table 1 metrics of one drive over one time window."""

    mean_abs_error_rad: float
    """mean |e|, e = θ_d − θ_l [rad]."""
    median_abs_error_rad: float
    """median |e| [rad]."""
    max_abs_error_rad: float
    """max |e| [rad]."""
    rms_error_rad: float
    """√(mean e²) [rad]."""
    control_fft_mean: float
    """Mean amplitude spectrum of the control signal u_m [-] (see module docstring)."""
    control_spectral_centroid_hz: float
    """Spectral centroid of u_m [Hz]."""
    saturation_fraction: float
    """Fraction of ticks with the driver's voltage clamped [-]."""

    def as_dict(self) -> dict[str, float]:
        return asdict(self)


def joint_metrics(error_rad: np.ndarray, control: np.ndarray, saturated: np.ndarray,
                  dt_s: float) -> list[JointMetrics]:
    """Metrics per drive for arrays of shape (n_tick, n_drive) (or (n_tick,): one drive).

    ``error_rad``: e = θ_d − θ_l [rad]; ``control``: the control signal (u_m) sampled every
    ``dt_s`` [s]; ``saturated``: bool clamp flags.
    """
    e = np.asarray(error_rad, dtype=float)
    e = e.reshape(e.shape[0], -1)
    u = np.asarray(control, dtype=float).reshape(e.shape)
    sat = np.asarray(saturated, dtype=bool).reshape(e.shape)
    a = np.abs(e)
    cols = (a.mean(axis=0), np.median(a, axis=0), a.max(axis=0),
            np.sqrt(np.mean(e * e, axis=0)), control_fft_mean(u, dt_s),
            spectral_centroid_hz(u, dt_s), sat.mean(axis=0))
    return [JointMetrics(*(float(c[i]) for c in cols)) for i in range(e.shape[1])]
