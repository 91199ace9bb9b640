"""NPZ files that explain themselves: every array with its unit, axes and meaning.

Every ``.npz`` a run directory holds (``joints.npz``, ``bodies.npz``, ``plan.npz``,
``arrays.npz``) carries, next to its arrays, a member ``header``: one JSON string (a NumPy
unicode scalar, readable without ``allow_pickle``) of the form::

    {"format": "rh2-sim npz 1",
     "labels": {"joint": ["left_hip_yaw", ...], "controller": ["ipid"], "xyz": ["x", "y", "z"]},
     "arrays": {"link_rad": {"unit": "rad", "axes": ["tick", "controller", "joint"],
                             "shape": [n, 1, 12], "dtype": "float64",
                             "description": "True link angle θ_l(t)"}, ...},
     ...}   # plus writer-specific keys (plan.npz: joint_names, phase_names, metadata)

``labels`` names the entries along a labelled axis (an axis not in ``labels``, e.g.
``tick``, is an index); units are SI (``1`` = dimensionless, ``bool`` = a flag, ``index`` =
an integer index). Read it with :func:`read_header`. docs/outputs.md lists every file.
"""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from rh2_sim.errors import ConfigError

__all__ = ["FORMAT", "ArraySpec", "header", "save_npz", "read_header"]

FORMAT = "rh2-sim npz 1"
"""Value of the header's ``format`` key."""


@dataclass(frozen=True)
class ArraySpec:
    """What one array holds: ``unit`` (SI, ``1``, ``bool`` or ``index``), the name of each
    axis and a one-line ``description``."""

    unit: str
    axes: tuple[str, ...]
    description: str

    def __post_init__(self) -> None:
        if not self.unit or not self.description:
            raise ValueError("ArraySpec needs a unit and a description")
        object.__setattr__(self, "axes", tuple(self.axes))


def header(arrays: Mapping[str, np.ndarray], specs: Mapping[str, ArraySpec],
           labels: Mapping[str, Sequence[str]], extra: Mapping | None = None) -> dict:
    """The JSON-ready header of ``arrays``; raises :class:`ValueError` if an array has no
    spec, a spec's axes do not match the array's dimensions, or a labelled axis has as many
    labels as entries."""
    missing = sorted(set(arrays) - set(specs))
    if missing:
        raise ValueError(f"arrays without a unit/axes spec: {missing}")
    out: dict = {"format": FORMAT, **(extra or {}),
                 "labels": {axis: [str(x) for x in names] for axis, names in labels.items()},
                 "arrays": {}}
    for name, value in arrays.items():
        spec, value = specs[name], np.asarray(value)
        if value.ndim != len(spec.axes):
            raise ValueError(f"{name}: {value.ndim} dimensions, spec axes {spec.axes}")
        for axis, size in zip(spec.axes, value.shape, strict=True):
            if axis in labels and len(labels[axis]) != size:
                raise ValueError(f"{name}: axis {axis!r} has {size} entries, "
                                 f"{len(labels[axis])} labels")
        out["arrays"][name] = {"unit": spec.unit, "axes": list(spec.axes),
                               "shape": list(value.shape), "dtype": str(value.dtype),
                               "description": spec.description}
    return out


def save_npz(path: str | Path, arrays: Mapping[str, np.ndarray],
             specs: Mapping[str, ArraySpec], labels: Mapping[str, Sequence[str]],
             extra: Mapping | None = None) -> Path:
    """Write ``arrays`` (compressed) and their :func:`header` to ``path``; return it."""
    path = Path(path)
    if "header" in arrays:
        raise ValueError("'header' is reserved for the JSON header")
    text = json.dumps(header(arrays, specs, labels, extra))
    # numpy's stub types the keywords like its own allow_pickle: bool
    payload: dict[str, Any] = {"header": np.array(text), **arrays}
    np.savez_compressed(path, **payload)
    return path


def read_header(path: str | Path) -> dict:
    """The JSON header of an NPZ written by :func:`save_npz`."""
    try:
        with np.load(Path(path), allow_pickle=False) as npz:
            return json.loads(str(npz["header"]))
    except (OSError, KeyError, ValueError) as exc:
        raise ConfigError(f"cannot read the header of {str(path)!r}: {exc}") from exc
