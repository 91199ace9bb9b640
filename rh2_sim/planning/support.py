"""Support polygons: the convex hull of the soles on the ground."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["SupportPolygon", "sole_corners"]


def sole_corners(center_xy: np.ndarray, length_m: float, width_m: float,
                 yaw_rad: float = 0.0) -> np.ndarray:
    """Corners of a sole rectangle centred on ``center_xy`` [m], its length along the sole's
    x axis turned by ``yaw_rad`` [rad] from the world's x axis, shape (4, 2)."""
    hx, hy = 0.5 * length_m, 0.5 * width_m
    offsets = np.array([[hx, hy], [-hx, hy], [-hx, -hy], [hx, -hy]])
    if yaw_rad != 0.0:
        c, s = np.cos(yaw_rad), np.sin(yaw_rad)
        offsets = offsets @ np.array([[c, s], [-s, c]])
    return np.asarray(center_xy, dtype=float)[:2] + offsets


def _convex_hull(points: np.ndarray) -> np.ndarray:
    """Counter-clockwise hull vertices (Andrew's monotone chain), no repeated point."""
    pts = sorted({(float(x), float(y)) for x, y in points})
    if len(pts) < 3:
        raise ValueError("a support polygon needs at least 3 distinct points")

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower: list = []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 1e-15:
            lower.pop()
        lower.append(p)
    upper: list = []
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 1e-15:
            upper.pop()
        upper.append(p)
    return np.array(lower[:-1] + upper[:-1])


@dataclass(frozen=True)
class SupportPolygon:
    """A convex support polygon in the ground plane.

    ``vertices`` [m], shape (n_vertex, 2), counter-clockwise.
    """

    vertices: np.ndarray

    def __post_init__(self) -> None:
        v = np.array(self.vertices, dtype=float)
        if v.ndim != 2 or v.shape[1] != 2 or v.shape[0] < 3:
            raise ValueError(f"vertices must have shape (n >= 3, 2), got {v.shape}")
        v.setflags(write=False)
        object.__setattr__(self, "vertices", v)

    @classmethod
    def hull_of(cls, points: np.ndarray) -> SupportPolygon:
        """Convex hull of ``points`` [m], shape (n, 2)."""
        return cls(_convex_hull(np.asarray(points, dtype=float)))

    def halfplanes(self) -> tuple[np.ndarray, np.ndarray]:
        """``(A, b)`` with unit-norm rows such that the polygon is ``A @ p <= b``.

        ``b - A @ p`` is then the distance of ``p`` to each edge's line [m].
        """
        v = self.vertices
        edges = np.roll(v, -1, axis=0) - v
        normals = np.column_stack([edges[:, 1], -edges[:, 0]])
        normals /= np.linalg.norm(normals, axis=1, keepdims=True)
        return normals, np.einsum("ij,ij->i", normals, v)

    def margin_m(self, points: np.ndarray) -> np.ndarray:
        """Signed distance of ``points`` (shape (..., 2)) to the boundary [m]; > 0 inside."""
        a, b = self.halfplanes()
        return np.min(b - np.asarray(points, dtype=float) @ a.T, axis=-1)

    @property
    def centroid(self) -> np.ndarray:
        """Area centroid [m], shape (2,)."""
        v = self.vertices
        w = np.roll(v, -1, axis=0)
        cross = v[:, 0] * w[:, 1] - w[:, 0] * v[:, 1]
        area = 0.5 * cross.sum()
        return ((v + w) * cross[:, None]).sum(axis=0) / (6.0 * area)
