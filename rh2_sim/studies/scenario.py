"""Single-joint benchmark scenarios (paper Sec. 4-5.1) as frozen configs and TOML files.

A scenario file has units in its key names; unknown keys raise
:class:`~rh2_sim.errors.ConfigError` naming the key and the valid ones::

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
    [run]
    duration_s = 10.0             # measured window, after the pre-roll
    pre_roll_s = 1.0              # simulated, recorded and reported, not in the Table 1 window
    seed = 0                      # encoder-noise generator

The plant is Table 2's nominal joint (:class:`~rh2_sim.params.JointFixtureParams`).
"""

from __future__ import annotations

import json
import tomllib
from dataclasses import asdict, dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any

from rh2_sim.errors import ConfigError, did_you_mean
from rh2_sim.params import BusFaults, BusParams
from rh2_sim.params.validation import check_nonnegative, check_positive
from rh2_sim.user_inputs import check_run_name, read_utf8_text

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


_SECTIONS = {
    "reference": {"amplitude_rad": "reference_amplitude_rad",
                  "frequency_hz": "reference_frequency_hz"},
    "load": {"amplitude_nm": "load_amplitude_nm", "frequency_hz": "load_frequency_hz"},
    "run": {"duration_s": "duration_s", "pre_roll_s": "pre_roll_s", "seed": "seed"},
    "bus": {k: k for k in ("cycle_s", "sensor_delay_s", "actuator_delay_s",
                           "encoder_noise_rad")},
    "faults": {k: k for k in ("sensor_frame_loss", "command_frame_loss", "sensor_jitter_s",
                              "encoder_outages_s")},
}
_TOP = ("name", "description", "gains")


def _check_keys(where: str, got, valid) -> None:
    for key in got:
        if key not in valid:
            raise ConfigError(f"unknown key {where}{key!r}{did_you_mean(key, valid)}; "
                              f"valid keys: {', '.join(valid)}")


def _from_dict(raw: dict, default_name: str) -> JointScenario:
    _check_keys("", raw, (*_TOP, *_SECTIONS))
    kw = {k: raw[k] for k in _TOP if k in raw}
    kw.setdefault("name", default_name)
    bus: dict[str, Any] = {}
    faults: dict[str, Any] = {}
    for section, keys in _SECTIONS.items():
        table = raw.get(section, {})
        if not isinstance(table, dict):
            raise ConfigError(f"[{section}] must be a table, not {table!r}")
        _check_keys(f"{section}.", table, tuple(keys))
        for key, value in table.items():
            {"bus": bus, "faults": faults}.get(section, kw)[keys[key]] = value
    try:
        return JointScenario(bus=BusParams(**bus, faults=BusFaults(**faults)), **kw)
    except TypeError as exc:  # wrong value type for a str field etc.
        raise ConfigError(f"invalid scenario: {exc}") from exc


def load_scenario(name_or_path: str | Path) -> JointScenario:
    """A shipped scenario by name (``"paper"``, ``"feasible"``) or a TOML file by path."""
    text = str(name_or_path)
    if text in SCENARIO_NAMES:
        raw = resources.files("rh2_sim.data").joinpath(f"joint/{text}.toml").read_text("utf-8")
        default = text
    else:
        path = Path(text)
        if not path.is_file():
            raise ConfigError(f"scenario {text!r} is neither a file nor one of: "
                              f"{', '.join(SCENARIO_NAMES)}{did_you_mean(text, SCENARIO_NAMES)}")
        raw, default = read_utf8_text(path, "scenario file"), path.stem
    try:
        data = tomllib.loads(raw)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"scenario {text!r}: invalid TOML: {exc}") from exc
    return _from_dict(data, default)


def scenario_to_toml(s: JointScenario) -> str:
    """The resolved scenario as TOML (every key explicit); loads back to an equal object."""
    def q(v):
        if isinstance(v, list | tuple):
            return "[" + ", ".join(q(x) for x in v) + "]"
        if isinstance(v, str):  # JSON escapes are TOML basic-string escapes (not raw DEL)
            return json.dumps(v, ensure_ascii=False).replace("\x7f", "\\u007f")
        return repr(v)
    lines = [f"{k} = {q(getattr(s, k))}" for k in _TOP]
    bus = asdict(s.bus)
    values = {"bus": bus, "faults": bus["faults"]}
    for section, keys in _SECTIONS.items():
        lines.append(f"\n[{section}]")
        for key, attr in keys.items():
            v = values[section][attr] if section in values else getattr(s, attr)
            lines.append(f"{key} = {q(v)}")
    return "\n".join(lines) + "\n"
