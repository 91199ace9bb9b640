"""Encoder noise with one seeded generator per simulation row.

:class:`rh2_sim.bus.EncoderNoise` draws every row from one generator, so a row's noise
would depend on which other rows share its model. Here row i has its own generator
``default_rng(seed_i)``; a sample's noise is then the same whatever batch it runs in, and
whatever controller drives it (rows with equal seeds get equal noise).

As in :class:`~rh2_sim.bus.EncoderNoise`, each generator fills a block of ticks at once;
numpy fills arrays in order, so the values are exactly those of one draw per tick.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

__all__ = ["PerRowNoise"]


class PerRowNoise:
    """Additive white Gaussian noise σ_i [rad] per row, from per-row seeded generators.

    Args:
        sigma_rad: σ per drive, shape (n_sim, n_joint) or broadcastable to it.
        seeds: one non-negative integer seed per row (n_sim).
    """

    block_ticks = 256
    """Ticks drawn at once per generator."""

    def __init__(self, sigma_rad: np.ndarray | float, seeds: Sequence[int]):
        self.sigma_rad = np.asarray(sigma_rad, dtype=float)
        self.seeds = tuple(int(s) for s in seeds)
        unique = sorted(set(self.seeds))
        self._gens = [np.random.default_rng(s) for s in unique]
        self._row_of = np.array([unique.index(s) for s in self.seeds])
        self._block: np.ndarray | None = None  # (ticks, n_sim, n_joint), rows expanded
        self._next = 0

    def __call__(self, reading_rad: np.ndarray) -> np.ndarray:
        """``reading_rad`` (n_sim, n_joint) plus one fresh sample per element."""
        block = self._block
        if block is None or self._next == block.shape[0]:
            n_joint = reading_rad.shape[1]
            draws = np.stack([g.standard_normal((self.block_ticks, n_joint))
                              for g in self._gens], axis=1)
            block = self._block = self.sigma_rad * draws[:, self._row_of]
            self._next = 0
        elif block.shape[2] != reading_rad.shape[1]:
            raise ValueError("PerRowNoise: the reading's shape changed mid-block")
        noise = block[self._next]
        self._next += 1
        return reading_rad + noise
