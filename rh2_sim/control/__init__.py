"""Joint controllers (pure numpy, vectorised over ``(n_sim, n_joint)``), their registry and
their compositions (stacked rows, grouped columns, error coordinates around a reference)."""

from rh2_sim.control.adrc import AdrcController, AdrcGains
from rh2_sim.control.around_reference import AroundReference
from rh2_sim.control.base import DriveCommand, JointController, Observation, Reference
from rh2_sim.control.grouped import GroupedController
from rh2_sim.control.hlpid import HlpidController, HlpidGains
from rh2_sim.control.identification import SecondOrderModel, identify_second_order
from rh2_sim.control.ipid import IpidController, IpidGains
from rh2_sim.control.ipid2 import Ipid2Controller, Ipid2Gains
from rh2_sim.control.pid import PidController, PidGains
from rh2_sim.control.pidff import PidffController, PidffGains
from rh2_sim.control.registry import (
    CONTROLLER_NAMES,
    CONTROLLERS,
    GAINS_CLASSES,
    check_name,
    make_controller,
)
from rh2_sim.control.spec import ControllerSpec
from rh2_sim.control.stack import StackedController

__all__ = [
    "AdrcController",
    "AdrcGains",
    "AroundReference",
    "CONTROLLERS",
    "CONTROLLER_NAMES",
    "ControllerSpec",
    "DriveCommand",
    "GAINS_CLASSES",
    "GroupedController",
    "HlpidController",
    "HlpidGains",
    "Ipid2Controller",
    "Ipid2Gains",
    "IpidController",
    "IpidGains",
    "JointController",
    "Observation",
    "PidController",
    "PidGains",
    "PidffController",
    "PidffGains",
    "Reference",
    "SecondOrderModel",
    "StackedController",
    "check_name",
    "identify_second_order",
    "make_controller",
]
