"""The closed loop: a :class:`~rh2_sim.simulation.stepper.ClosedLoopStepper` (MuJoCo
physics, CAN bus, a vectorised joint controller) and its recorders
(:mod:`rh2_sim.simulation.recorders`), run tick by tick for a given duration."""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from rh2_sim.bus import BusTiming
from rh2_sim.control.base import JointController
from rh2_sim.plant.plant import Plant
from rh2_sim.simulation.pushes import PushSchedule
from rh2_sim.simulation.recorders import JointRecorder, Recorder
from rh2_sim.simulation.recording import Recording
from rh2_sim.simulation.signals import LoadSignal, ReferenceSignal
from rh2_sim.simulation.stepper import RUNAWAY_LINK_RAD, RUNAWAY_LINK_RAD_S, ClosedLoopStepper

__all__ = ["run_closed_loop", "RUNAWAY_LINK_RAD", "RUNAWAY_LINK_RAD_S"]


def run_closed_loop(
    plant: Plant,
    controller: JointController,
    reference: ReferenceSignal,
    timing: BusTiming,
    noise: Callable[[np.ndarray], np.ndarray],
    duration_s: float,
    *,
    load: LoadSignal | None = None,
    raise_on_divergence: bool = True,
    on_tick: Callable[[int, float], None] | None = None,
    initial_qpos: np.ndarray | None = None,
    fault_rng: np.random.Generator | None = None,
    recorders: Sequence[Recorder] = (),
    pushes: PushSchedule | None = None,
    before_control: Callable[[int, ClosedLoopStepper], None] | None = None,
) -> tuple[Recording, np.ndarray]:
    """Run ``duration_s`` of closed loop from rest at θ_d(0); return the joint recording and
    a boolean array (n_sim, n_joint) marking runaway drives.

    With ``raise_on_divergence`` a NaN or runaway raises :class:`DivergenceError` naming
    the time, the drive and the quantity; otherwise the drive is flagged and the run goes on
    (its later samples are meaningless but stay finite where MuJoCo allows).

    ``recorders`` record more channels beside the joint recording (read their ``result()``
    afterwards). ``on_tick(k, t)`` is called at every tick after the command is sent and the
    recorders have recorded, before the physics advances (progress, or raising
    :class:`DivergenceError` on a fall). ``initial_qpos`` sets the full configuration at
    reset (free-floating robots); the links then start at θ_d(0). Bus faults configured in
    ``timing`` draw from ``fault_rng`` (default: a generator seeded with 0). ``pushes``
    apply external forces at their exact physics steps
    (:class:`~rh2_sim.simulation.pushes.PushSchedule`). ``before_control(k, stepper)`` runs
    at each tick before the controller (:class:`ClosedLoopStepper`).
    """
    stepper = ClosedLoopStepper(plant, controller, reference, timing, noise, load=load,
                                raise_on_divergence=raise_on_divergence, fault_rng=fault_rng,
                                pushes=pushes, before_control=before_control)
    n_tick = stepper.ticks_in(duration_s)
    stepper.reset(initial_qpos)
    joints = JointRecorder()
    channels = (joints, *recorders)
    for recorder in channels:
        recorder.start(n_tick, stepper)
    send, advance = stepper.send, stepper.advance
    records = [recorder.record for recorder in channels]
    for k in range(n_tick):
        send(k)
        for record in records:
            record(k, stepper)
        if on_tick is not None:
            on_tick(k, stepper.t_s)
        advance()
    return joints.result(), stepper.diverged
