"""Per-row encoder noise (:class:`rh2_sim.bus.PerRowNoise`, used by the robustness studies):
one generator per seed, drawn in blocks."""

from __future__ import annotations

import numpy as np

from rh2_sim.bus import PerRowNoise


def test_blocks_give_the_values_of_one_draw_per_tick_from_each_rows_generator():
    seeds = [5, 7, 5, 9]  # rows 0 and 2 share a seed: they get the same noise
    sigma = np.array([[1e-3], [2e-3], [1e-3], [5e-4]])
    noise = PerRowNoise(sigma, seeds)
    gens = {s: np.random.default_rng(s) for s in sorted(set(seeds))}
    reading = np.linspace(-1.0, 1.0, 4)[:, None]
    for _ in range(2 * PerRowNoise.block_ticks + 3):  # across block boundaries
        draws = {s: g.standard_normal(1) for s, g in gens.items()}
        expected = reading + sigma * np.stack([draws[s] for s in seeds])
        np.testing.assert_array_equal(noise(reading), expected)


def test_a_rows_noise_does_not_depend_on_the_other_rows():
    alone = PerRowNoise(1e-3, [11])
    together = PerRowNoise(1e-3, [3, 11, 4])
    for _ in range(300):
        np.testing.assert_array_equal(alone(np.zeros((1, 1)))[0], together(np.zeros((3, 1)))[1])
