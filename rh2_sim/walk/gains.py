"""Per-joint controller gains of the legs (``models/rh2/gains.toml``) → one controller.

The file has one table per controller name: ``mode`` (``"around_reference"``: the
controller works on the deviation from θ_d, see :mod:`rh2_sim.control.around_reference`;
``"literal"``: on θ itself, as in the single-joint benchmark), ``default`` gains (keys of
that controller's gains dataclass; absent: the package defaults) and optional
``joint.<joint type>`` overrides applied to the left and the right joint of that type.
Joints with equal gains share one controller object (:class:`GroupedController`).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType

from rh2_sim.config import SCHEMA, check_keys, load_toml
from rh2_sim.control import check_name, make_controller
from rh2_sim.control.around_reference import AroundReference
from rh2_sim.control.base import JointController
from rh2_sim.control.grouped import GroupedController
from rh2_sim.control.registry import get as controller_spec
from rh2_sim.errors import ConfigError, did_you_mean
from rh2_sim.gains_file import check_gains_table, controller_tables
from rh2_sim.robot import LEG_JOINTS, MODELS_DIR

__all__ = ["GAINS_PATH", "MODES", "SCHEMA", "LegGains", "load_leg_gains"]

GAINS_PATH = MODELS_DIR / "gains.toml"
MODES = ("around_reference", "literal")
TABLE_KEYS = ("mode", "default", "joint", "note")
"""Keys of one controller's table."""


@dataclass(frozen=True)
class LegGains:
    """One controller's gains for the legs."""

    controller: str
    mode: str = "literal"
    default: Mapping[str, object] = field(default_factory=dict)
    """Gains shared by every joint (controller's gains-dataclass keys)."""
    joint: Mapping[str, Mapping[str, object]] = field(default_factory=dict)
    """Overrides per joint type (``"knee"``, ``"ankle_pitch"``, …)."""

    def __post_init__(self) -> None:
        check_name(self.controller)
        if self.mode not in MODES:
            raise ConfigError(f"{self.controller}.mode = {self.mode!r}; choose one of: "
                              f"{', '.join(MODES)}")
        for jt in self.joint:
            if jt not in LEG_JOINTS:
                raise ConfigError(f"{self.controller}.joint.{jt}: unknown joint type"
                                  f"{did_you_mean(jt, LEG_JOINTS)}; choose one of: "
                                  f"{', '.join(LEG_JOINTS)}")
        object.__setattr__(self, "default", MappingProxyType(dict(self.default)))
        object.__setattr__(self, "joint", MappingProxyType(
            {k: MappingProxyType(dict(v)) for k, v in self.joint.items()}))

    def for_joint(self, joint_name: str) -> dict[str, object]:
        """Gains of ``joint_name`` (``"left_knee"`` → defaults + ``joint.knee``)."""
        kind = joint_name.split("_", 1)[1]
        return {**self.default, **self.joint.get(kind, {})}

    def build(self, joint_names: Sequence[str]) -> JointController:
        """One controller over the columns ``joint_names`` (equal gains share an object)."""
        groups: dict[tuple, list[int]] = {}
        for j, name in enumerate(joint_names):
            key = tuple(sorted(self.for_joint(name).items()))
            groups.setdefault(key, []).append(j)
        ctrls = []
        for key in groups:
            c = make_controller(self.controller, dict(key) or None)
            ctrls.append(AroundReference(c) if self.mode == "around_reference" else c)
        return GroupedController(self.controller, ctrls, list(groups.values()))


def load_leg_gains(controller: str, path: str | Path = GAINS_PATH) -> LegGains:
    """Read ``controller``'s table of ``path``; a controller absent from the file runs with
    its spec's default table (:attr:`~rh2_sim.control.spec.ControllerSpec.leg_gains`), or
    literally with the package defaults if it has none.

    The whole file is checked (:mod:`rh2_sim.gains_file`): tables named after controllers
    only (a misspelt ``[ipdi]`` is refused, not ignored), ``schema`` = 1 if present, in each
    table only ``mode``, ``default``, ``joint`` and ``note``, and ``default`` / ``joint``
    gains that the controller's gains dataclass accepts. A binary or empty file is refused.
    """
    path = Path(path)
    where = f"leg gains {str(path)!r}"
    tables = controller_tables(load_toml(path, "leg gains", binary_message=True), where)
    legs = {name: _leg_gains(name, table, where) for name, table in tables.items()}
    if controller in legs:
        return legs[controller]
    default = controller_spec(controller).leg_gains
    if default is None:
        return LegGains(controller=controller)
    return _leg_gains(controller, dict(default), f"controller {controller!r}'s default leg "
                                                 "gains")


def _leg_gains(controller: str, table: dict, where: str) -> LegGains:
    """One controller's table of a leg-gains file, every gain checked."""
    check_keys(table, TABLE_KEYS, controller, file=where)
    default = check_gains_table(controller, table.get("default", {}), where,
                                f"{controller}.default")
    joint = table.get("joint", {})
    if not isinstance(joint, dict):
        raise ConfigError(f"{where}: {controller}.joint = {joint!r} is invalid; allowed: a "
                          "table of joint types")
    overrides = {jt: check_gains_table(controller, g, where, f"{controller}.joint.{jt}")
                 for jt, g in joint.items()}
    return LegGains(controller=controller, mode=table.get("mode", "literal"),
                    default=default, joint=overrides)
