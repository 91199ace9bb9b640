"""Step adjustment in a pushed walk (issue 13, :mod:`rh2_sim.balance.step_adjustment`): a
forward push during a swing moves that foot's landing by about the DCM error the
stabilizer measured beyond the threshold (capture-point stepping). Short walks: the two-step
plan up to just after the pushed swing's touchdown."""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from rh2_sim.balance.step_adjustment import step_adjustment_m
from rh2_sim.params.disturbances import Push
from rh2_sim.walk import WalkConfig, run_walk

LIFT_OFF_S, TOUCHDOWN_S = 0.7, 1.2
"""The left swing of ``two_step_plan`` [s] (plan time)."""
FREEZE = 0.8
"""The fraction of the swing after which the target is frozen (heading.EARLY_CONTACT_FRACTION)."""


def _walk(scenario, plan, gain: float):
    stab = replace(scenario.stabilizer, heading_feedback="always", step_adjustment_gain=gain,
                   step_adjustment_threshold_m=0.01, max_step_adjustment_m=0.05)
    probe = WalkConfig(scenario=scenario, stabilizer=True)
    start = round(probe.settle_s + LIFT_OFF_S + 0.1, 4)
    push = Push(body="trunk", start_s=start, duration_s=0.1, force_n=(130.0, 0.0, 0.0))
    config = WalkConfig(scenario=replace(scenario, stabilizer=stab, disturbances=(push,)),
                        stabilizer=True)
    return config, run_walk(config, plan, stop_s=config.settle_s + TOUCHDOWN_S + 0.15)


def test_a_forward_push_moves_the_landing_by_the_measured_dcm_error(two_step_plan):
    scenario, plan = two_step_plan
    config, plain = _walk(scenario, plan, 0.0)
    _, adjusted = _walk(scenario, plan, 1.0)
    t = adjusted.time_s
    frozen = int(np.searchsorted(t, config.settle_s + LIFT_OFF_S
                                 + FREEZE * (TOUCHDOWN_S - LIFT_OFF_S)))
    predicted = step_adjustment_m(adjusted.stabilizer.dcm_error_m[frozen - 1], (1.0, 0.0),
                                  0.01, 0.05)  # forward/backward only (k_y = 0)
    assert predicted[0] > 0.01  # the push is large enough to step for
    moved = adjusted.bodies.left_sole_m[-1, :2] - plain.bodies.left_sole_m[-1, :2]
    assert abs(moved[0] - predicted[0]) < 0.3 * predicted[0], (moved, predicted)
    assert predicted[1] == 0.0 and abs(moved[1]) < 0.003, (moved, predicted)
    # the right (stance) foot stayed where it was
    still = adjusted.bodies.right_sole_m[-1, :2] - plain.bodies.right_sole_m[-1, :2]
    assert np.all(np.abs(still) < 0.003), still
