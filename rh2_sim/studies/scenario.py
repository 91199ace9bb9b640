"""Single-joint benchmark scenarios (paper Sec. 4-5.1) as frozen configs and TOML files.

A scenario file has units in its key names; it is read strictly (:mod:`rh2_sim.config`):
unknown keys raise :class:`~rh2_sim.errors.ConfigError` naming the key and the valid ones,
a value of the wrong type names ``section.key``, an optional ``schema = 1`` is the format's
version::

    name = "feasible"
    description = "…"
    gains = "feasible"            # tuned-gains file rh2_sim/data/gains/<gains>.toml ("" = defaults)
    [reference]                   # θ_d = A_u sin(2π f_u t)
    amplitude_rad = 0.1
    frequency_hz = 5.0
    [load]                        # τ_l = A_d sin(2π f_d t)
    amplitude_nm = 25.0
    frequency_hz = 15.0
    [bus]                         # BusParams fields
    encoder_noise_rad = 5e-5
    [faults]                      # BusFaults fields (optional; none by default)
    sensor_frame_loss = 0.05
    [encoder]                     # EncoderParams fields (optional; 0 = ideal, the default)
    link_counts_per_rev = 131072  # 17-bit absolute link encoder
    motor_counts_per_rev = 2000   # 500-line quadrature ×4
    [run]
    duration_s = 10.0             # measured window, after the pre-roll
    pre_roll_s = 1.0              # simulated, recorded and reported, not in the Table 1 window
    seed = 0                      # encoder-noise generator

The plant is Table 2's nominal joint (:class:`~rh2_sim.params.JointFixtureParams`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

from rh2_sim.config import (
    check_keys,
    check_value,
    dump_toml,
    from_dict,
    load_toml,
    loads_toml,
    table_of,
    to_dict,
)
from rh2_sim.errors import ConfigError, did_you_mean
from rh2_sim.params import BusFaults, BusParams, EncoderParams
from rh2_sim.params.validation import check_nonnegative, check_positive
from rh2_sim.user_inputs import check_run_name

__all__ = ["JointScenario", "SCENARIO_NAMES", "load_scenario", "scenario_to_toml"]

SCENARIO_NAMES = ("paper", "feasible")
"""Scenarios shipped in ``rh2_sim/data/joint/``."""


@dataclass(frozen=True)
class JointScenario:
    """Reference, load, bus and run length of one benchmark."""

    name: str = "custom"
    """Names the default run directory ``runs/joint-<name>-<time>``: 1 to 64 of
    A-Z a-z 0-9 . _ -, not starting with '.' (:data:`rh2_sim.user_inputs.NAME_RULE`)."""
    description: str = ""
    gains: str = ""
    """Name of the tuned-gains file in ``rh2_sim/data/gains`` ("" = controller defaults)."""
    reference_amplitude_rad: float = 1.0
    """A_u [rad]."""
    reference_frequency_hz: float = 5.0
    """f_u [Hz]."""
    load_amplitude_nm: float = 25.0
    """A_d [N·m]."""
    load_frequency_hz: float = 15.0
    """f_d [Hz]."""
    bus: BusParams = field(default_factory=BusParams)
    duration_s: float = 10.0
    """Measured window after the pre-roll [s]."""
    pre_roll_s: float = 1.0
    """Settling period before the window [s]: simulated, recorded and reported separately."""
    seed: int = 0
    """Seed of the encoder-noise generator."""
    encoder: EncoderParams = field(default_factory=EncoderParams)
    """Encoder counts of the fixture's joint (``[encoder]``; default: ideal encoders)."""

    def __post_init__(self) -> None:
        check_run_name("name", self.name)
        check_nonnegative("reference.amplitude_rad", self.reference_amplitude_rad)
        check_nonnegative("reference.frequency_hz", self.reference_frequency_hz)
        check_nonnegative("load.amplitude_nm", self.load_amplitude_nm)
        check_nonnegative("load.frequency_hz", self.load_frequency_hz)
        check_positive("run.duration_s", self.duration_s)
        check_nonnegative("run.pre_roll_s", self.pre_roll_s)
        if isinstance(self.seed, bool) or not isinstance(self.seed, int) or self.seed < 0:
            raise ConfigError(f"run.seed = {self.seed!r} is invalid; allowed: an integer >= 0")


_SECTIONS = {  # table → (prefix of its JointScenario fields, its keys)
    "reference": ("reference_", ("amplitude_rad", "frequency_hz")),
    "load": ("load_", ("amplitude_nm", "frequency_hz")),
    "run": ("", ("duration_s", "pre_roll_s", "seed")),
}
_TOP = ("name", "description", "gains")


def _from_dict(raw: dict, default_name: str) -> JointScenario:
    """The scenario of a parsed file (strict: :mod:`rh2_sim.config`)."""
    check_keys(raw, (*_TOP, *_SECTIONS, "bus", "faults", "encoder"), "")
    kw = {k: check_value(JointScenario, k, raw[k], k) for k in _TOP if k in raw}
    kw.setdefault("name", default_name)
    for section, (prefix, keys) in _SECTIONS.items():
        table = table_of(raw, section)
        check_keys(table, keys, section)
        kw.update({prefix + k: check_value(JointScenario, prefix + k, v, f"{section}.{k}")
                   for k, v in table.items()})
    faults = from_dict(BusFaults, table_of(raw, "faults"), "faults", encoder_outage_joints=())
    bus = from_dict(BusParams, table_of(raw, "bus"), "bus", faults=faults)
    encoder = from_dict(EncoderParams, table_of(raw, "encoder"), "encoder")
    return JointScenario(bus=bus, encoder=encoder, **kw)


def load_scenario(name_or_path: str | Path) -> JointScenario:
    """A shipped scenario by name (``"paper"``, ``"feasible"``) or a TOML file by path."""
    text = str(name_or_path)
    if text in SCENARIO_NAMES:
        raw = resources.files("rh2_sim.data").joinpath(f"joint/{text}.toml").read_text("utf-8")
        return _from_dict(loads_toml(raw, f"scenario {text!r}"), text)
    path = Path(text)
    if not path.is_file():
        raise ConfigError(f"scenario {text!r} is neither a file nor one of: "
                          f"{', '.join(SCENARIO_NAMES)}{did_you_mean(text, SCENARIO_NAMES)}")
    return _from_dict(load_toml(path, "scenario file"), path.stem)


def scenario_to_toml(s: JointScenario) -> str:
    """The resolved scenario as TOML (every key explicit); loads back to an equal object."""
    data: dict = {k: getattr(s, k) for k in _TOP}
    for section, (prefix, keys) in _SECTIONS.items():
        data[section] = {k: getattr(s, prefix + k) for k in keys}
    data["bus"] = {k: v for k, v in to_dict(s.bus).items() if k != "faults"}
    data["faults"] = {k: v for k, v in to_dict(s.bus.faults).items()
                      if k != "encoder_outage_joints"}
    if not s.encoder.ideal:  # ideal encoders: the file as before the option existed
        data["encoder"] = to_dict(s.encoder)
    return dump_toml(data)
