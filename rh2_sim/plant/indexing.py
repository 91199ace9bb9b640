"""Index arrays into MuJoCo's arrays as slices where they can be (no physics)."""

from __future__ import annotations

import numpy as np

__all__ = ["as_slice"]


def as_slice(index: np.ndarray) -> slice | np.ndarray:
    """An index array, flattened, as an equivalent slice when its entries are evenly spaced
    (reads through a slice are views and writes skip numpy's fancy indexing); otherwise
    the flat array."""
    flat = np.asarray(index).reshape(-1)
    if flat.size == 1:
        return slice(int(flat[0]), int(flat[0]) + 1)
    step = int(flat[1] - flat[0])
    if step > 0 and np.all(np.diff(flat) == step):
        return slice(int(flat[0]), int(flat[-1]) + 1, step)
    return flat
