"""External pushes applied inside the physics stepping, exact on the physics-step grid.

A push is a constant world-frame force on one body's centre of mass (MuJoCo
``xfrc_applied``) over the physics steps ``[start, stop)``. The closed loop steps the
physics in blocks of one control period; a block that a push starts or ends inside is split
at those steps, so the force acts on exactly ``stop − start`` physics steps whatever the
control cycle. Outside the pushes' span the blocks are stepped whole (no cost).
"""

from __future__ import annotations

from collections.abc import Sequence

import mujoco
import numpy as np

from rh2_sim.errors import ParameterError, did_you_mean
from rh2_sim.params.disturbances import Push
from rh2_sim.plant.drive import delay_steps
from rh2_sim.plant.plant import Plant

__all__ = ["PushSchedule", "check_push_bodies"]


def check_push_bodies(pushes: Sequence[Push], model: mujoco.MjModel) -> None:
    """Refuse a push on a body ``model`` does not have, listing its bodies."""
    names = [model.body(i).name for i in range(1, model.nbody)]
    for push in pushes:
        if push.body not in names:
            raise ParameterError("disturbances.body", push.body,
                                 "a body of the simulated model: " + ", ".join(names)
                                 + did_you_mean(push.body, names))


class PushSchedule:
    """The pushes of one run on one model, in physics steps of ``physics_step_s`` [s]."""

    def __init__(self, pushes: Sequence[Push], model: mujoco.MjModel, physics_step_s: float):
        check_push_bodies(pushes, model)
        self.pushes = tuple(pushes)
        self.body = np.array([model.body(p.body).id for p in pushes], dtype=int)
        self.start = np.array([delay_steps("disturbances.start_s", p.start_s, physics_step_s)
                               for p in pushes], dtype=np.int64)
        self.stop = self.start + np.array(
            [delay_steps("disturbances.duration_s", p.duration_s, physics_step_s)
             for p in pushes], dtype=np.int64)
        self.force = np.array([p.force_n for p in pushes], dtype=float).reshape(-1, 3)
        self.bodies, self._row = np.unique(self.body, return_inverse=True)
        """Bodies pushed (MuJoCo ids), and each push's row among them."""
        self.edges = np.unique(np.concatenate([self.start, self.stop]))
        self._first = int(self.start.min()) if pushes else 0
        self._last = int(self.stop.max()) if pushes else -1

    def touches(self, step: int, n_steps: int) -> bool:
        """True if the block of physics steps ``[step, step + n_steps)`` needs the pushes'
        stepping (a push acts in it, or one ended at its first step)."""
        return step + n_steps > self._first and step <= self._last

    def force_at(self, step: int) -> np.ndarray:
        """Force rows [N] (world frame) on :attr:`bodies` at physics step ``step``: the sum
        of the pushes acting then (0 where none acts), shape (n_body, 3)."""
        out = np.zeros((self.bodies.size, 3))
        active = (self.start <= step) & (step < self.stop)
        np.add.at(out, self._row[active], self.force[active])
        return out

    def step(self, plant: Plant, step: int, n_steps: int) -> None:
        """Advance ``plant`` from physics step ``step`` by ``n_steps``, the pushes' forces
        set (and cleared) at their exact steps."""
        inner = self.edges[(self.edges > step) & (self.edges < step + n_steps)]
        bounds = [step, *map(int, inner), step + n_steps]
        xfrc = plant.data.xfrc_applied
        for a, b in zip(bounds[:-1], bounds[1:], strict=False):
            xfrc[self.bodies, :3] = self.force_at(a)
            plant.step(b - a)
        xfrc[self.bodies, :3] = self.force_at(step + n_steps)

