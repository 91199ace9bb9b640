"""A causal FIR filter on a ring buffer, vectorised over arrays of any shape."""

from __future__ import annotations

import numpy as np

from rh2_sim.errors import ParameterError

__all__ = ["CausalFir"]


class CausalFir:
    """``y(t_k) = Σ_j w[j] x(t_{k−j})`` with the weights newest first.

    The buffer holds the last n samples, each an array of shape ``shape`` (typically
    ``(n_sim, n_joint)``). Before n samples have been seen the missing past is taken equal to
    the first sample (the signal was at rest before it was first observed), so a constant
    signal gives ``Σ w · x`` from the first tick on.
    """

    def __init__(self, weights: np.ndarray):
        w = np.asarray(weights, dtype=float)
        if w.ndim != 1 or w.size == 0 or not np.all(np.isfinite(w)):
            raise ParameterError("weights", weights, "a non-empty 1-D array of finite numbers")
        self._w = w.copy()
        self._w.setflags(write=False)
        self._buf: np.ndarray | None = None
        self._head = -1
        n = w.size
        # row h: the weights laid out for a ring whose newest sample sits in slot h
        self._ring_w = np.empty((n, n))
        for h in range(n):
            self._ring_w[h, (h - np.arange(n)) % n] = self._w
        self._ring_w_col = self._ring_w[:, :, np.newaxis]  # row h as a column (n, 1)
        self._flat: np.ndarray | None = None  # the buffer as (n, size), a view
        self._rows_added = False  # the sum over the taps as a reduction (size > 1)

    @property
    def weights(self) -> np.ndarray:
        """Read-only weights, newest first, shape (n,)."""
        return self._w

    @property
    def length(self) -> int:
        """Number of taps n."""
        return self._w.size

    def reset(self) -> None:
        """Forget the stored past; the next sample will pre-fill the buffer."""
        self._buf = None
        self._head = -1

    def update(self, x: np.ndarray) -> np.ndarray:
        """Push sample ``x`` (any fixed shape) and return the filtered value, same shape."""
        x = np.asarray(x, dtype=float)
        buf = self._buf
        if buf is None or buf.shape[1:] != x.shape:
            n = self._w.size
            buf = self._buf = np.repeat(x[np.newaxis], n, axis=0)
            self._flat = buf.reshape(n, -1)
            self._rows_added = self._flat.shape[1] > 1
            self._head = head = 0
        else:
            head = self._head + 1
            if head == self._w.size:
                head = 0
            self._head = head
            buf[head] = x
        # Σ_j w_j x_j as a running sum over the taps (slot order), not a BLAS product or a
        # pairwise reduction: every column is summed in the same order whatever the number
        # of columns, so a sample's result does not depend on how samples are batched. With
        # two or more columns a reduction over the first axis of the C-ordered (n, size)
        # terms adds the rows one by one (the same sums as ``cumsum(axis=0)[-1]``, without
        # forming the partial sums); one column is a 1-D reduction, which numpy sums
        # pairwise from 8 terms on, so it keeps the running sum.
        terms = self._ring_w_col[head] * self._flat
        if self._rows_added:
            return _add_reduce(terms, axis=0).reshape(x.shape)
        return terms.cumsum(axis=0)[-1].reshape(x.shape)


_add_reduce = np.add.reduce
