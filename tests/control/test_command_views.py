"""The controllers' cheap array views: read-only, sharing memory, never aliasing state."""

from __future__ import annotations

import numpy as np
import pytest

from rh2_sim.control.base import Observation, Reference
from rh2_sim.control.ipid import IpidController
from rh2_sim.control.limits import drive_command, readonly_view


@pytest.mark.parametrize("shape", [(1, 12), (3, 12)])
def test_readonly_view_is_broadcast_to_without_a_copy(shape):
    a = np.arange(12.0).reshape(1, 12)
    view = readonly_view(a, shape)
    assert view.shape == shape and np.shares_memory(view, a)
    assert np.array_equal(view, np.broadcast_to(a, shape))
    with pytest.raises(ValueError):
        view[0, 0] = 1.0
    assert a.flags.writeable  # the original stays writeable


def test_drive_command_feedforward_cannot_write_into_the_reference():
    ref = Reference(np.zeros((1, 4)), np.ones((1, 4)), np.full((1, 4), 2.0))
    cmd = drive_command(np.zeros((1, 4)), ref)
    for a in (cmd.velocity_rad_s, cmd.acceleration_rad_s2):
        with pytest.raises(ValueError):
            a += 1.0
    assert np.array_equal(ref.velocity_rad_s, np.ones((1, 4)))


def test_measurement_is_a_fresh_array_each_tick():
    c = IpidController()
    c.reset((1, 3), 0.0024)
    ref = Reference(*(np.zeros((1, 3)) for _ in range(3)))
    y = np.array([[0.1, 0.2, 0.3]])
    obs = Observation(0.0, y, np.ones((1, 3), dtype=bool), ref, ref)
    first = c.measurement(obs)
    first[:] = 9.0  # a caller scribbling on it changes neither the input nor the hold
    again = c.measurement(Observation(0.0, y, np.zeros((1, 3), dtype=bool), ref, ref))
    assert np.array_equal(again, y) and np.array_equal(y, [[0.1, 0.2, 0.3]])
