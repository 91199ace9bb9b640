"""Physical parameters: frozen, validated dataclasses with SI units in their names."""

from rh2_sim.params.actuator import ActuatorParams, JointFixtureParams
from rh2_sim.params.bus import BusParams
from rh2_sim.params.drive import DriveParams
from rh2_sim.params.encoder import EncoderParams
from rh2_sim.params.faults import BusFaults
from rh2_sim.params.friction import FrictionBiasWarning, FrictionParams, friction_bias_on_purpose
from rh2_sim.params.gear import GearParams
from rh2_sim.params.motor import MotorParams
from rh2_sim.params.table2 import TABLE2, Table2Row, table2_row

__all__ = [
    "ActuatorParams",
    "BusFaults",
    "BusParams",
    "DriveParams",
    "EncoderParams",
    "FrictionParams",
    "FrictionBiasWarning",
    "friction_bias_on_purpose",
    "GearParams",
    "JointFixtureParams",
    "MotorParams",
    "TABLE2",
    "Table2Row",
    "table2_row",
]
