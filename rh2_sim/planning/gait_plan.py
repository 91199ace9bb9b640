"""The planner's output: references on the control clock, saved to / loaded from NPZ."""

from __future__ import annotations

import json
from dataclasses import dataclass, fields
from pathlib import Path

import numpy as np

from rh2_sim.errors import ConfigError
from rh2_sim.npz_header import ArraySpec, save_npz
from rh2_sim.planning.gait import Gait

__all__ = ["GaitPlan", "PLAN_ARRAYS"]

_META = ("joint_names", "gait", "metadata")

_SJ = ("sample", "joint")
PLAN_ARRAYS: dict[str, ArraySpec] = {
    "time_s": ArraySpec("s", ("sample",), "sample time k · control_dt_s"),
    "q_rad": ArraySpec("rad", _SJ, "joint position reference θ_d"),
    "qd_rad_per_s": ArraySpec("rad/s", _SJ, "joint velocity reference"),
    "qdd_rad_per_s2": ArraySpec("rad/s²", _SJ, "joint acceleration reference"),
    "configuration": ArraySpec("m | 1 | rad", ("sample", "q"),
                               "whole-body Pinocchio configuration: free-flyer base position "
                               "[m], quaternion (x, y, z, w) [1], then joints in URDF order "
                               "[rad]"),
    "generalized_velocity": ArraySpec("m/s | rad/s", ("sample", "v"),
                                      "whole-body velocity: base linear [m/s] and angular "
                                      "[rad/s] in the base frame, then joints [rad/s]"),
    "generalized_acceleration": ArraySpec("m/s² | rad/s²", ("sample", "v"),
                                          "whole-body acceleration, same convention as "
                                          "generalized_velocity"),
    "left_sole_m": ArraySpec("m", ("sample", "xyz"), "left sole position target, world"),
    "right_sole_m": ArraySpec("m", ("sample", "xyz"), "right sole position target, world"),
    "com_m": ArraySpec("m", ("sample", "xyz"), "centre of mass target, world"),
    "com_velocity_m_per_s": ArraySpec("m/s", ("sample", "xyz"), "CoM velocity target"),
    "com_acceleration_m_per_s2": ArraySpec("m/s²", ("sample", "xyz"),
                                           "CoM acceleration target"),
    "zmp_m": ArraySpec("m", ("sample", "xy"), "cart-table ZMP of the planned CoM, world"),
    "zmp_margin_m": ArraySpec("m", ("sample",), "distance of zmp_m inside the support "
                                                "polygon's boundary"),
    "whole_body_zmp_m": ArraySpec("m", ("sample", "xy"), "ZMP the planned whole-body motion "
                                                         "asks of the floor (Pinocchio RNEA), "
                                                         "world"),
    "support_vertices_m": ArraySpec("m", ("sample", "vertex", "xy"),
                                    "support polygon, counter-clockwise, padded by repeating "
                                    "the last vertex"),
    "support_vertex_count": ArraySpec("1", ("sample",), "real vertex count of the sample's "
                                                        "support polygon"),
    "phase": ArraySpec("index", ("sample",), "phase of the sample, index into the header's "
                                             "gait.phases (and phase_names)"),
}
"""Unit, axes and meaning of every :class:`GaitPlan` array (``plan.npz``'s header)."""


@dataclass(frozen=True)
class GaitPlan:
    """Joint, foot, CoM and ZMP references of one gait, sampled every ``control_dt_s``.

    ``n_t`` samples, ``n_j`` joints in the order of ``joint_names``. Arrays are read-only.
    ``gait`` holds the footsteps and phases the plan was made for (what the walk's metrics,
    figures and the sizing read). Soles are flat, turned by their yaw (the gait's
    footholds, interpolated in a swing; not stored as arrays), and the trunk upright,
    heading midway between the soles.
    """

    time_s: np.ndarray
    """Sample times [s], shape (n_t,), ``k · control_dt_s``."""
    joint_names: tuple[str, ...]
    q_rad: np.ndarray
    """Joint position references θ_d [rad], shape (n_t, n_j)."""
    qd_rad_per_s: np.ndarray
    """Joint velocity references θ̇_d [rad/s], shape (n_t, n_j)."""
    qdd_rad_per_s2: np.ndarray
    """Joint acceleration references θ̈_d [rad/s²], shape (n_t, n_j)."""
    configuration: np.ndarray
    """Whole-body Pinocchio configuration, shape (n_t, nq): free-flyer base position [m]
    and quaternion (x, y, z, w), then the joints in URDF order [rad]."""
    generalized_velocity: np.ndarray
    """Whole-body velocity, shape (n_t, nv): base twist in Pinocchio's free-flyer
    convention (linear [m/s], angular [rad/s], in the base frame), then joints [rad/s]."""
    generalized_acceleration: np.ndarray
    """Whole-body acceleration, shape (n_t, nv), same convention [m/s², rad/s²]."""
    left_sole_m: np.ndarray
    """Left sole frame position target [m], shape (n_t, 3)."""
    right_sole_m: np.ndarray
    """Right sole frame position target [m], shape (n_t, 3)."""
    com_m: np.ndarray
    """CoM target [m], shape (n_t, 3)."""
    com_velocity_m_per_s: np.ndarray
    com_acceleration_m_per_s2: np.ndarray
    zmp_m: np.ndarray
    """Cart-table ZMP of the planned CoM [m], shape (n_t, 2)."""
    zmp_margin_m: np.ndarray
    """Distance of ``zmp_m`` inside the support polygon's boundary [m], shape (n_t,)."""
    whole_body_zmp_m: np.ndarray
    """ZMP of the planned whole-body motion (its swing leg and trunk included; Pinocchio's
    RNEA, :func:`~rh2_sim.planning.multibody_zmp.multibody_zmp_m`) [m], shape (n_t, 2)."""
    support_vertices_m: np.ndarray
    """Support polygon per sample [m], shape (n_t, max_vertex, 2), counter-clockwise,
    padded by repeating the last vertex; ``support_vertex_count`` tells the real count."""
    support_vertex_count: np.ndarray
    """Vertices of each sample's polygon, shape (n_t,)."""
    phase: np.ndarray
    """Phase index per sample into ``gait.phases``, shape (n_t,)."""
    gait: Gait
    """Initial footholds, footsteps and phases (:class:`~rh2_sim.planning.gait.Gait`)."""
    metadata: dict
    """Scenario name, robot, timing, achieved margins and IK residuals (JSON-able)."""

    def __post_init__(self) -> None:
        n_t = np.asarray(self.time_s).shape[0]
        for f in fields(self):
            if f.name in _META:
                continue
            value = np.array(getattr(self, f.name))
            if value.shape[0] != n_t:
                raise ValueError(f"{f.name} has {value.shape[0]} samples, time_s has {n_t}")
            value.setflags(write=False)
            object.__setattr__(self, f.name, value)
        object.__setattr__(self, "joint_names", tuple(self.joint_names))
        if not isinstance(self.gait, Gait):
            raise ValueError(f"gait must be a Gait, got {type(self.gait).__name__}")
        if n_t and (self.phase.min() < 0 or self.phase.max() >= len(self.gait.phases)):
            raise ValueError(f"phase indices outside the gait's {len(self.gait.phases)} phases")
        if self.q_rad.shape != (n_t, len(self.joint_names)):
            raise ValueError(f"q_rad has shape {self.q_rad.shape}, expected (n_t, n_joint)")

    @property
    def n_samples(self) -> int:
        return int(self.time_s.shape[0])

    @property
    def phase_names(self) -> tuple[str, ...]:
        """Name of each phase of ``gait``, in time order."""
        return self.gait.phase_names

    @property
    def phase_labels(self) -> tuple[str, ...]:
        """Phase name of each sample."""
        return tuple(self.phase_names[i] for i in self.phase)

    def support_polygon_m(self, k: int) -> np.ndarray:
        """Vertices of sample ``k``'s support polygon [m], shape (n_vertex, 2)."""
        return self.support_vertices_m[k, : self.support_vertex_count[k]]

    def save(self, path: str | Path) -> Path:
        """Write an ``.npz`` file (arrays plus a JSON header, :mod:`rh2_sim.npz_header`,
        which also holds ``joint_names``, ``phase_names``, ``gait`` and ``metadata``);
        returns the path."""
        arrays = {f.name: getattr(self, f.name) for f in fields(self) if f.name not in _META}
        meta = {"joint_names": list(self.joint_names), "phase_names": list(self.phase_names),
                "gait": self.gait.to_dict(), "metadata": self.metadata}
        return save_npz(path, arrays, PLAN_ARRAYS,
                        {"joint": self.joint_names, "xyz": "xyz", "xy": "xy"}, meta)

    @classmethod
    def load(cls, path: str | Path) -> GaitPlan:
        """Read a plan written by :meth:`save`."""
        try:
            with np.load(Path(path), allow_pickle=False) as npz:
                header = json.loads(str(npz["header"]))
                names = [f.name for f in fields(cls) if f.name not in _META]
                missing = [n for n in names if n not in npz.files]
                arrays = {n: npz[n] for n in names if n not in missing}
        except (OSError, KeyError, ValueError) as exc:
            raise ConfigError(f"cannot read gait plan {str(path)!r}: {exc}") from exc
        if missing:
            raise ConfigError(f"cannot read gait plan {str(path)!r}: it has no "
                              f"{', '.join(repr(n) for n in missing)} (written by an older "
                              "rh2-sim): plan it again")
        if "gait" not in header:
            raise ConfigError(f"cannot read gait plan {str(path)!r}: its header has no 'gait' "
                              "(footsteps and phases; written by an older rh2-sim): plan it "
                              "again")
        try:
            gait = Gait.from_dict(header["gait"])
        except ConfigError as exc:
            raise ConfigError(f"cannot read gait plan {str(path)!r}: {exc}") from exc
        return cls(**arrays, joint_names=header["joint_names"], gait=gait,
                   metadata=header["metadata"])
