"""Tick-by-tick recording of what the joint recording does not hold: bodies, soles, CoM,
contacts. A recorder of the closed loop (:class:`rh2_sim.simulation.recorders.Recorder`):
it records the tick's state before the physics advances.

Where the compiled functions of :mod:`rh2_sim.simulation.native_batch` are available, a
tick's copies and contact sums are one C call (the same numbers: tests/simulation/
test_native_batch.py), and a recorder started on a batch member
(:class:`~rh2_sim.simulation.batch_stepper.MemberView`) is recorded by the batch's stepping
threads right after the member's physics step; only the trunk's tilt (``numpy.arccos`` of
the recorded cosine, as the Python path) is left to :meth:`BodyRecorder.record`."""

from __future__ import annotations

import ctypes
from dataclasses import dataclass, fields

import numpy as np

from rh2_sim.npz_header import ArraySpec
from rh2_sim.robot import FLOOR_NAME
from rh2_sim.simulation import native_batch
from rh2_sim.simulation.batch_stepper import MemberView
from rh2_sim.simulation.stepper import ClosedLoopStepper

__all__ = ["BodyRecording", "BodyRecorder", "BODY_ARRAYS"]

BODY_ARRAYS: dict[str, ArraySpec] = {
    "body_names": ArraySpec("name", ("body",), "MuJoCo body names (world body excluded); "
                                               "body id = index + 1"),
    "body_position_m": ArraySpec("m", ("tick", "body", "xyz"), "body frame origin, world"),
    "body_quaternion_wxyz": ArraySpec("1", ("tick", "body", "wxyz"),
                                      "body orientation quaternion (w, x, y, z), world"),
    "left_sole_m": ArraySpec("m", ("tick", "xyz"), "left sole site position, world"),
    "right_sole_m": ArraySpec("m", ("tick", "xyz"), "right sole site position, world"),
    "com_m": ArraySpec("m", ("tick", "xyz"), "whole-robot centre of mass, world"),
    "trunk_tilt_rad": ArraySpec("rad", ("tick",), "angle between the trunk's z axis and the "
                                                  "vertical"),
    "left_normal_force_n": ArraySpec("N", ("tick",), "floor normal force on the left sole"),
    "right_normal_force_n": ArraySpec("N", ("tick",), "floor normal force on the right sole"),
    "foreign_contact_body": ArraySpec("index", ("tick",),
                                      "MuJoCo id of a non-sole body touching the floor, -1 if "
                                      "none (a fall)"),
    "left_sole_reference_m": ArraySpec("m", ("tick", "xyz"), "planned left sole position at "
                                                             "the tick, world"),
    "right_sole_reference_m": ArraySpec("m", ("tick", "xyz"), "planned right sole position "
                                                              "at the tick, world"),
    "com_reference_m": ArraySpec("m", ("tick", "xyz"), "planned centre of mass at the tick, "
                                                       "world"),
}
"""Unit, axes and meaning of every array of a walk's ``bodies.npz``."""


@dataclass(frozen=True)
class BodyRecording:
    """Arrays per control tick (n_tick first). Read-only; world frame, SI units."""

    body_names: tuple[str, ...]
    body_position_m: np.ndarray
    """Body frame origins [m], shape (n_tick, n_body, 3) (world body excluded)."""
    body_quaternion_wxyz: np.ndarray
    """Body orientations, shape (n_tick, n_body, 4)."""
    left_sole_m: np.ndarray
    """Left sole site position [m], shape (n_tick, 3)."""
    right_sole_m: np.ndarray
    com_m: np.ndarray
    """Whole-robot centre of mass [m], shape (n_tick, 3)."""
    trunk_tilt_rad: np.ndarray
    """Angle between the trunk's z axis and the vertical [rad], shape (n_tick,)."""
    left_normal_force_n: np.ndarray
    """Floor normal force on the left sole [N], shape (n_tick,)."""
    right_normal_force_n: np.ndarray
    foreign_contact_body: np.ndarray
    """Per tick, the id of a non-sole body touching the floor, or −1; shape (n_tick,)."""

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            if isinstance(value, np.ndarray):
                value.setflags(write=False)

    def sole_m(self, side: str) -> np.ndarray:
        return self.left_sole_m if side == "left" else self.right_sole_m

    def normal_force_n(self, side: str) -> np.ndarray:
        return self.left_normal_force_n if side == "left" else self.right_normal_force_n

    def arrays(self) -> dict[str, np.ndarray]:
        """Every array field by name (for NPZ)."""
        return {f.name: getattr(self, f.name) for f in fields(self)
                if isinstance(getattr(self, f.name), np.ndarray)}


_sum = np.add.reduce


class BodyRecorder:
    """Fills a :class:`BodyRecording` from the stepper's plant (a walk's legs: one MuJoCo
    model with a ``trunk`` body, ``left_sole``/``right_sole`` sites and geoms and the
    floor)."""

    def start(self, n_tick: int, stepper: ClosedLoopStepper) -> None:
        """Prepare for ``n_tick`` ticks of the stepper's model and data."""
        model, data = stepper.plant.model, stepper.plant.data
        self.m, self.d = model, data
        self.bodies = np.arange(1, model.nbody)
        self.names = tuple(model.body(int(b)).name for b in self.bodies)
        self.trunk = model.body("trunk").id
        self.sites = np.array([model.site(f"{s}_sole").id for s in ("left", "right")])
        self.sole_geoms = np.array([model.geom(f"{s}_sole").id for s in ("left", "right")])
        self.floor = model.geom(FLOOR_NAME).id
        n_b = self.bodies.size
        self.pos = np.empty((n_tick, n_b, 3))
        self.quat = np.empty((n_tick, n_b, 4))
        self.soles = np.empty((n_tick, 2, 3))
        self.com = np.empty((n_tick, 3))
        self.tilt = np.empty(n_tick)
        self.fn = np.zeros((n_tick, 2))
        self.foreign = np.full(n_tick, -1)
        self.n = 0
        # views into MjData (its arrays never move), fetched once rather than every tick
        self._xpos, self._xquat = data.xpos[1:], data.xquat[1:]
        self._site_xpos, self._com = data.site_xpos, data.subtree_com[self.trunk]
        self._xmat = data.xmat
        a, b = (int(i) for i in self.sites)
        self._soles = (data.site_xpos[a:a + 2] if b == a + 1 else None)
        """The two sole sites as one view when their ids are consecutive (no gather)."""
        self._trunk_zz = data.xmat[self.trunk, 8:9]  # cos(tilt): the trunk's z·z
        self._left_geom, self._right_geom = (int(g) for g in self.sole_geoms)
        self._contact_key: bytes | None = None  # the last classified contacts' geom pairs
        self._contacts: tuple[np.ndarray, np.ndarray, int] = (np.empty(0, bool),) * 2 + (-1,)
        self._native = self._native_struct(n_tick)
        if self._native is not None and isinstance(stepper, MemberView):
            stepper.batch.attach_bodies(stepper.index, self._native)

    def _native_struct(self, n_tick: int) -> native_batch.BodiesStruct | None:
        """The C recorder's view of this recorder's arrays (None: the Python path)."""
        lib = native_batch.library()
        if lib is None or self.foreign.dtype != np.int64:
            return None
        self._cos = np.empty(n_tick)
        """The trunk's z·z per tick (the tilt's cosine), written by the C recorder."""
        self._filled = np.zeros(1, dtype=np.int64)
        """The last tick the C recorder wrote + 1 (a batch's threads write ahead)."""
        s = native_batch.BodiesStruct()
        s.m, s.d, s.n_tick, s.trunk = self.m._address, self.d._address, n_tick, self.trunk
        s.site_left, s.site_right = (int(i) for i in self.sites)
        s.geom_left, s.geom_right, s.floor = self._left_geom, self._right_geom, self.floor
        s.pos, s.quat, s.soles = (a.ctypes.data for a in (self.pos, self.quat, self.soles))
        s.com, s.cos_tilt, s.fn = (a.ctypes.data for a in (self.com, self._cos, self.fn))
        s.foreign, s.filled = self.foreign.ctypes.data, self._filled.ctypes.data
        self._record_c, self._native_ref = lib.bodies_record, ctypes.byref(s)
        return s

    def record(self, k: int, stepper: ClosedLoopStepper) -> None:
        """Keep tick ``k`` of the data's current state."""
        if self._native is not None:
            if self._filled[0] <= k:  # not written ahead by a batch's stepping thread
                self._record_c(self._native_ref, k)
            self.tilt[k] = np.arccos(min(max(float(self._cos[k]), -1.0), 1.0))
            self.n = k + 1
            return
        d = self.d
        self.pos[k] = self._xpos
        self.quat[k] = self._xquat
        self.soles[k] = self._site_xpos[self.sites] if self._soles is None else self._soles
        self.com[k] = self._com
        self.tilt[k] = np.arccos(min(max(float(self._trunk_zz[0]), -1.0), 1.0))
        if d.ncon:
            con = d.contact
            geom = con.geom
            key = geom.tobytes()
            if key != self._contact_key:  # other geom pairs than the last tick's
                self._contact_key, self._contacts = key, self._classify(geom)
            left, right, foreign_body = self._contacts
            # elliptic cones: the first row of a contact's constraint block is its normal
            normal = d.efc_force[con.efc_address]
            self.fn[k, 0] = _sum(normal[left])  # ndarray.sum without its Python wrapper
            self.fn[k, 1] = _sum(normal[right])
            if foreign_body >= 0:
                self.foreign[k] = foreign_body
        self.n = k + 1

    def _classify(self, geom: np.ndarray) -> tuple[np.ndarray, np.ndarray, int]:
        """For contacts' geom pairs (ncon, 2): which touch the left sole, which the right,
        and the body of the first other geom touching (−1 if none). Kept while the pairs
        stay the same from tick to tick."""
        first = geom[:, 0]
        other = np.where(first == self.floor, geom[:, 1], first)
        left, right = other == self._left_geom, other == self._right_geom
        foreign = other[~(left | right)]
        return left, right, int(self.m.geom_bodyid[foreign[0]]) if foreign.size else -1

    def result(self) -> BodyRecording:
        n = self.n
        return BodyRecording(
            body_names=self.names, body_position_m=self.pos[:n].copy(),
            body_quaternion_wxyz=self.quat[:n].copy(), left_sole_m=self.soles[:n, 0].copy(),
            right_sole_m=self.soles[:n, 1].copy(), com_m=self.com[:n].copy(),
            trunk_tilt_rad=self.tilt[:n].copy(), left_normal_force_n=self.fn[:n, 0].copy(),
            right_normal_force_n=self.fn[:n, 1].copy(),
            foreign_contact_body=self.foreign[:n].copy())
