"""Simple solids (box, cylinder, sphere) and the inertia of a set of them.

Link masses are given per solid; inertia tensors follow from the solid formulas and the
parallel-axis theorem, never typed by hand.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np

from rh2_sim.errors import ParameterError
from rh2_sim.params.validation import check_choice, check_finite, check_positive

__all__ = ["Solid", "MassProperties", "mass_properties", "SHAPES", "AXES"]

SHAPES = ("box", "cylinder", "sphere")
AXES = ("x", "y", "z")
_SIZE_LEN = {"box": 3, "cylinder": 2, "sphere": 1}


@dataclass(frozen=True)
class Solid:
    """A homogeneous solid fixed to a link, axis-aligned with the link frame.

    ``size_m``: box (length x, width y, height z) [m]; cylinder (radius, length) [m] with its
    axis along ``axis``; sphere (radius,) [m].
    """

    shape: str
    size_m: tuple[float, ...]
    mass_kg: float
    center_m: tuple[float, float, float] = (0.0, 0.0, 0.0)
    """Centre of the solid in the link frame [m]."""
    axis: str = "z"
    """Cylinder axis (``x``, ``y`` or ``z``); ignored for boxes and spheres."""
    rgba: tuple[float, float, float, float] = (0.6, 0.6, 0.65, 1.0)

    def __post_init__(self) -> None:
        check_choice("solid.shape", self.shape, SHAPES)
        check_choice("solid.axis", self.axis, AXES)
        if len(self.size_m) != _SIZE_LEN[self.shape]:
            raise ParameterError(
                "solid.size_m", self.size_m, f"{_SIZE_LEN[self.shape]} numbers for a {self.shape}"
            )
        for s in self.size_m:
            check_positive("solid.size_m", s)
        check_positive("solid.mass_kg", self.mass_kg)
        if len(self.center_m) != 3:
            raise ParameterError("solid.center_m", self.center_m, "3 numbers")
        for c in self.center_m:
            check_finite("solid.center_m", c)

    def inertia_about_center(self) -> np.ndarray:
        """Inertia tensor about the solid's centre, link axes [kg·m²], shape (3, 3)."""
        m = self.mass_kg
        if self.shape == "box":
            a, b, c = self.size_m
            return np.diag([m * (b * b + c * c), m * (a * a + c * c), m * (a * a + b * b)]) / 12.0
        if self.shape == "sphere":
            (r,) = self.size_m
            return np.eye(3) * (0.4 * m * r * r)
        r, h = self.size_m
        axial = 0.5 * m * r * r
        transverse = m * (3.0 * r * r + h * h) / 12.0
        diag = [transverse] * 3
        diag[AXES.index(self.axis)] = axial
        return np.diag(diag)

    def half_extents_m(self) -> np.ndarray:
        """Half-size of the solid's axis-aligned bounding box [m], shape (3,)."""
        if self.shape == "box":
            return 0.5 * np.asarray(self.size_m)
        if self.shape == "sphere":
            return np.full(3, self.size_m[0])
        r, h = self.size_m
        ext = np.full(3, r)
        ext[AXES.index(self.axis)] = 0.5 * h
        return ext


@dataclass(frozen=True)
class MassProperties:
    """Mass [kg], centre of mass [m] (link frame) and inertia about the CoM [kg·m²]."""

    mass_kg: float
    com_m: np.ndarray
    inertia_kg_m2: np.ndarray


def mass_properties(solids: Iterable[Solid]) -> MassProperties:
    """Combine solids with the parallel-axis theorem."""
    solids = tuple(solids)
    if not solids:
        raise ParameterError("solids", solids, "at least one solid")
    mass = sum(s.mass_kg for s in solids)
    com = np.asarray(sum(s.mass_kg * np.asarray(s.center_m, dtype=float) for s in solids)) / mass
    inertia = np.zeros((3, 3))
    for s in solids:
        d = np.asarray(s.center_m, dtype=float) - com
        inertia += s.inertia_about_center() + s.mass_kg * (d @ d * np.eye(3) - np.outer(d, d))
    com.setflags(write=False)
    inertia.setflags(write=False)
    return MassProperties(mass, com, inertia)
