"""PAL Robotics' Talos as shipped by the installed ``example-robot-data`` package.

The package has no Python loader; its files live in its data directory
(``<prefix>/share/example-robot-data/robots/talos_data``), found at run time from the
installed distribution's file list, never copied. Read from there: the URDF
(``talos_reduced.urdf``: kinematics, inertials, joint limits) and the SRDF
(``talos.srdf``: the ``half_sitting`` reference posture and the foot size).
"""

from __future__ import annotations

import importlib.metadata
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from functools import cache
from pathlib import Path
from types import MappingProxyType

from rh2_sim.errors import ConfigError

__all__ = ["TalosSource", "talos_source", "xml_value", "DISTRIBUTION", "URDF_NAME", "SRDF_NAME"]

DISTRIBUTION = "example-robot-data"
URDF_NAME = "talos_reduced.urdf"
"""The Talos URDF example-robot-data's own loaders use (32 joints, no mesh needed)."""
SRDF_NAME = "talos.srdf"
_DATA = "robots/talos_data/"


def xml_value(element: ET.Element, path: str, attribute: str, where: str | Path) -> str:
    """The ``attribute`` of ``element.find(path)`` (``path`` ``""``: of ``element``); a
    missing element or attribute is a :class:`ConfigError` naming both and ``where``."""
    found = element.find(path) if path else element
    value = None if found is None else found.get(attribute)
    if value is None:
        raise ConfigError(f"{where}: <{element.tag} name={element.get('name')!r}> has no "
                          f"{path + '/' if path else ''}@{attribute}")
    return value


@dataclass(frozen=True)
class TalosSource:
    """Where the installed package keeps Talos, and what its SRDF says."""

    version: str
    """Installed ``example-robot-data`` version."""
    urdf_path: Path
    srdf_path: Path

    @property
    def half_sitting_rad(self) -> MappingProxyType:
        """The SRDF's ``half_sitting`` group state: Talos joint name → angle [rad]
        (the root joint's 7 numbers are left out)."""
        root = _parse(self.srdf_path)
        for state in root.iter("group_state"):
            if state.get("name") == "half_sitting":
                return MappingProxyType({
                    xml_value(j, "", "name", self.srdf_path):
                    float(xml_value(j, "", "value", self.srdf_path))
                    for j in state.iter("joint")
                    if j.get("name") != "root_joint"})
        raise ConfigError(f"{self.srdf_path}: no group_state 'half_sitting'")

    @property
    def half_sitting_root_height_m(self) -> float:
        """Height of the root (``base_link``) above the soles in ``half_sitting`` [m]."""
        root = _parse(self.srdf_path)
        for state in root.iter("group_state"):
            if state.get("name") == "half_sitting":
                for j in state.iter("joint"):
                    if j.get("name") == "root_joint":
                        return float(xml_value(j, "", "value", self.srdf_path).split()[2])
        raise ConfigError(f"{self.srdf_path}: half_sitting has no root_joint value")

    @property
    def foot_size_m(self) -> tuple[float, float, float]:
        """(length along x, width along y, ankle height) of the left foot [m], from the
        SRDF's ``specificities/feet`` (its ``width`` is along x, ``height`` along y)."""
        size = _parse(self.srdf_path).find("specificities/feet/left/size")
        if size is None:
            raise ConfigError(f"{self.srdf_path}: no specificities/feet/left/size")
        width, height, depth = (float(xml_value(size, "", a, self.srdf_path))
                                for a in ("width", "height", "depth"))
        return (width, height, depth)


@cache
def _parse(path: Path) -> ET.Element:
    return ET.parse(path).getroot()


@cache
def talos_source() -> TalosSource:
    """Locate Talos in the installed ``example-robot-data``.

    Raises :class:`~rh2_sim.errors.ConfigError` if the package or its Talos files are
    missing."""
    try:
        dist = importlib.metadata.distribution(DISTRIBUTION)
    except importlib.metadata.PackageNotFoundError:
        raise ConfigError(f"Talos needs the {DISTRIBUTION!r} package: pip install "
                          f"{DISTRIBUTION}") from None
    found = {}
    for f in dist.files or ():
        name = str(f)
        if _DATA in name and name.endswith(("/" + URDF_NAME, "/" + SRDF_NAME)):
            found[name.rsplit("/", 1)[1]] = Path(str(dist.locate_file(f))).resolve()
    for name in (URDF_NAME, SRDF_NAME):
        if name not in found or not found[name].is_file():
            raise ConfigError(f"{DISTRIBUTION} {dist.version} has no {_DATA}…/{name}")
    return TalosSource(dist.version, found[URDF_NAME], found[SRDF_NAME])
