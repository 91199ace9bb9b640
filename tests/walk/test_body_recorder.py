"""The body recorder's contact bookkeeping: classified once per set of geom pairs."""

from __future__ import annotations

import numpy as np

from rh2_sim.walk import WalkConfig, run_walk
from rh2_sim.walk.bodies import BodyRecorder
from tests.conftest import DEFAULT_GAIT


class _ClassifyEveryTick(BodyRecorder):
    """The same recorder with its classification of the contacts redone at every tick."""

    def record(self, k, stepper):
        self._contact_key = None
        super().record(k, stepper)


def test_contact_forces_and_foreign_bodies_equal_a_classification_at_every_tick(
        shipped_plan):
    scenario, plan = shipped_plan(DEFAULT_GAIT)
    fresh = _ClassifyEveryTick()
    # past the left foot's lift-off and touchdown: the set of contacts changes
    result = run_walk(WalkConfig(scenario=scenario), plan, recorders=(fresh,), stop_s=1.9)
    kept, every = result.bodies, fresh.result()
    assert np.array_equal(kept.left_normal_force_n, every.left_normal_force_n)
    assert np.array_equal(kept.right_normal_force_n, every.right_normal_force_n)
    assert np.array_equal(kept.foreign_contact_body, every.foreign_contact_body)
    unloaded = every.left_normal_force_n == 0.0
    assert unloaded.any() and (~unloaded).any()  # the left sole left the floor and came back
    assert every.right_normal_force_n.min() > 0.0
