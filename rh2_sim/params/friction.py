"""Harmonic Drive friction parameters (paper Eq. 6)."""

from __future__ import annotations

import warnings
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass

from rh2_sim.params.validation import check_choice, check_finite, check_nonnegative, check_range

__all__ = ["FrictionParams", "FrictionBiasWarning", "friction_bias_on_purpose", "VISCOUS_SIDES"]

VISCOUS_SIDES = ("joint", "motor")


class FrictionBiasWarning(UserWarning):
    """|ΔC_t| > C_t: the constant friction term drives the joint at rest (legal)."""


@contextmanager
def friction_bias_on_purpose() -> Iterator[None]:
    """Within this block |ΔC_t| > C_t is drawn or probed on purpose (the stability domain and
    the Monte Carlo study reach it and record it): :class:`FrictionBiasWarning` is dropped,
    every other warning is passed on unchanged."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        yield
    for w in caught:
        if not issubclass(w.category, FrictionBiasWarning):
            warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)


@dataclass(frozen=True)
class FrictionParams:
    """``τ_fr = f_t dθ_m/dt + C_t sign(dθ_m/dt) + ΔC_t`` on the motor shaft (Eq. 6).

    Where f_t acts is a documented choice (docs/paper-readings.md §8): Table 2's 6.5e-3
    N·m·s/rad on the motor shaft would cap the motor near 55 rad/s, so by default it is read
    as the joint-side coefficient f_c and reflected to the motor as f_t / (α_m N²).
    ``viscous_side="motor"`` gives the literal reading.

    ΔC_t is a constant torque on the motor shaft. While the shaft turns, Coulomb friction is
    C_t + ΔC_t forwards and C_t − ΔC_t backwards; at rest the breakaway torques are
    asymmetric in the same way. With |ΔC_t| > C_t the "friction" would drive the joint, which
    is legal (the stable domain reaches it) but flagged with a warning.
    """

    viscous_nm_s_per_rad: float = 6.5e-3
    """Viscous coefficient f_t [N·m·s/rad], on the side named by ``viscous_side``."""
    viscous_side: str = "joint"
    """Where ``viscous_nm_s_per_rad`` acts: ``"joint"`` (default) or ``"motor"``."""
    coulomb_nm: float = 0.0203
    """Global Coulomb friction C_t [N·m], motor side."""
    coulomb_asymmetry_nm: float = -0.0025
    """Difference of Coulomb friction ΔC_t [N·m], motor side."""
    load_coefficient: float = 0.0
    """μ of Eq. 3 [-]: a load-dependent Coulomb term μ |τ_fl| at the joint, τ_fl the torque
    the transmission carries (the spring torque); on the motor shaft the breakaway and
    sliding friction become C_t + μ |τ_fl| / (α_m N). 0 (default, the paper's Eq. 6) drops
    it. docs/plant.md "Load-dependent friction"."""

    def __post_init__(self) -> None:
        check_nonnegative("friction.viscous_nm_s_per_rad", self.viscous_nm_s_per_rad)
        check_choice("friction.viscous_side", self.viscous_side, VISCOUS_SIDES)
        check_nonnegative("friction.coulomb_nm", self.coulomb_nm)
        check_finite("friction.coulomb_asymmetry_nm", self.coulomb_asymmetry_nm)
        check_range("friction.load_coefficient", self.load_coefficient, 0.0, 1.0)
        if abs(self.coulomb_asymmetry_nm) > self.coulomb_nm:
            warnings.warn(
                f"friction.coulomb_asymmetry_nm = {self.coulomb_asymmetry_nm!r} exceeds "
                f"coulomb_nm = {self.coulomb_nm!r}: the constant term drives the joint at rest",
                FrictionBiasWarning,
                stacklevel=3,
            )

    def motor_viscous_nm_s_per_rad(self, ratio: float, torque_transfer: float) -> float:
        """Viscous coefficient seen by the motor shaft [N·m·s/rad]."""
        if self.viscous_side == "motor":
            return self.viscous_nm_s_per_rad
        return self.viscous_nm_s_per_rad / (torque_transfer * ratio**2)

    def motor_load_coefficient(self, ratio: float, torque_transfer: float) -> float:
        """μ / (α_m N) [-]: motor-side Coulomb friction [N·m] per N·m of transmitted joint
        torque (Eq. 6's reflection of joint-side Coulomb terms)."""
        return self.load_coefficient / (torque_transfer * ratio)
