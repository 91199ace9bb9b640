"""``ipid2``: second-order i-PID on θ_l'' = F + α v (beyond the paper's ν = 1)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rh2_sim.control.base import Observation
from rh2_sim.control.ipid import IpidController, IpidGains
from rh2_sim.control.spec import ControllerSpec

__all__ = ["Ipid2Gains", "Ipid2Controller", "SPEC"]


@dataclass(frozen=True)
class Ipid2Gains(IpidGains):
    """i-PID gains for ν = 2 (α in [1/s²]); the PID is the PD(+I) of a second-order loop.

    Defaults: α of the order of c/J_l ≈ 667 s⁻² (Table 2: a link hung on a spring whose
    other end follows v); a coarse grid on a 40 Hz-driver, ζ_l = 0.01 test joint preferred
    α = 1500 s⁻² (a larger α also keeps the F̂ recursion stable, as for ν = 1), K_P = 0.6,
    K_I = 3 s⁻¹, K_D = 0.01 s, T = 12 ms. Loop: e'' = −α(K_P e + K_D ė + K_I ∫e).
    """

    alpha: float = 1500.0
    """α [1/s²]: gain of v in θ_l'' = F + α v."""
    window_s: float = 0.012
    """Window T of the F estimator and of ė [s] (delay T/2)."""
    kp: float = 0.6
    """K_P [-]."""
    ki: float = 3.0
    """K_I [1/s]."""
    kd: float = 0.01
    """K_D [s]."""


class Ipid2Controller(IpidController):
    """``v = (θ̈_d(t + T_ca) − F̂)/α + K_P e + K_I ∫e + K_D ė`` with ν = 2 (F̂ in rad/s²)."""

    name = "ipid2"
    gains_cls = Ipid2Gains
    nu = 2

    def _reference_derivative(self, obs: Observation) -> np.ndarray:
        return obs.ref_actuated.acceleration_rad_s2


SPEC = ControllerSpec(
    name="ipid2", controller_cls=Ipid2Controller, gains_cls=Ipid2Gains, color="tab:purple",
    description="second-order i-PID on the ultra-local model θ'' = F + α v (beyond the paper)",
    tuning_bounds={"alpha": (100.0, 2e4), "kp": (1e-3, 5.0), "ki": (1e-3, 20.0),
                   "kd": (1e-4, 0.05)})
