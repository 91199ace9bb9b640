"""The closed-loop humanoid step (paper Sec. 5.2): legs, references, controllers, metrics."""

from rh2_sim.walk.bodies import BodyRecorder, BodyRecording
from rh2_sim.walk.config import WalkConfig
from rh2_sim.walk.falls import FallCriteria, FallReport, detect_fall
from rh2_sim.walk.gains import GAINS_PATH, LegGains, load_leg_gains
from rh2_sim.walk.legs import LegPlant, build_leg_plant
from rh2_sim.walk.reference import PlanReference
from rh2_sim.walk.run import WalkResult, run_walk

__all__ = [
    "BodyRecorder",
    "BodyRecording",
    "FallCriteria",
    "FallReport",
    "GAINS_PATH",
    "LegGains",
    "LegPlant",
    "PlanReference",
    "WalkConfig",
    "WalkResult",
    "build_leg_plant",
    "detect_fall",
    "load_leg_gains",
    "run_walk",
]
