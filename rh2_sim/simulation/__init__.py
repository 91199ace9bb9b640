"""The closed loop: a stepper (physics + bus + controller), its recorders, what they record."""

from rh2_sim.simulation.fault_rng import fault_generator
from rh2_sim.simulation.loop import RUNAWAY_LINK_RAD, run_closed_loop
from rh2_sim.simulation.recorders import (
    JointRecorder,
    Recorder,
    VoltageDemandRecorder,
    WindingTemperatureRecorder,
)
from rh2_sim.simulation.recording import Recording
from rh2_sim.simulation.signals import LoadSignal, ReferenceSignal, Sinusoid, SinusoidalLoad
from rh2_sim.simulation.stepper import ClosedLoopStepper

__all__ = [
    "ClosedLoopStepper",
    "JointRecorder",
    "LoadSignal",
    "RUNAWAY_LINK_RAD",
    "Recorder",
    "Recording",
    "ReferenceSignal",
    "Sinusoid",
    "SinusoidalLoad",
    "VoltageDemandRecorder",
    "WindingTemperatureRecorder",
    "fault_generator",
    "run_closed_loop",
]
