"""Controllers by name: one registry of :class:`~rh2_sim.control.spec.ControllerSpec`.

``make_controller("ipid", {"alpha": 40.0})`` builds one; :func:`register` adds a controller
(the six shipped ones are registered here, from the ``SPEC`` of their module);
:func:`names`, :func:`get` and :func:`check_name` are what every other module reads.
``CONTROLLER_NAMES``, ``CONTROLLERS`` and ``GAINS_CLASSES`` are live read-only views of the
registry (a controller registered later appears in them).
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping, Sequence
from typing import Any

from rh2_sim.control import adrc, hlpid, ipid, ipid2, pid, pidff
from rh2_sim.control.base import JointController
from rh2_sim.control.spec import ControllerSpec
from rh2_sim.errors import ConfigError, did_you_mean

__all__ = ["CONTROLLER_NAMES", "CONTROLLERS", "GAINS_CLASSES", "ControllerSpec", "check_name",
           "get", "make_controller", "names", "register", "specs", "unregister", "uses_model"]

_SPECS: dict[str, ControllerSpec] = {}


def register(spec: ControllerSpec) -> ControllerSpec:
    """Add ``spec`` (after the ones already registered); refuses a name in use."""
    if not isinstance(spec, ControllerSpec):
        raise ConfigError(f"register() takes a ControllerSpec, not {type(spec).__name__}")
    if spec.name in _SPECS or spec.name == "all":
        raise ConfigError(f"controller {spec.name!r} is already registered")
    _SPECS[spec.name] = spec
    return spec


def unregister(name: str) -> None:
    """Remove controller ``name`` (tests that registered one)."""
    _SPECS.pop(check_name(name))


def names() -> tuple[str, ...]:
    """Registered controller names, in registration order."""
    return tuple(_SPECS)


def specs() -> tuple[ControllerSpec, ...]:
    """Registered specs, in registration order."""
    return tuple(_SPECS.values())


def check_name(name: object) -> str:
    """``name`` if it is a registered controller; else one line naming it, the nearest
    name and every choice (:class:`ConfigError`)."""
    if not isinstance(name, str) or name not in _SPECS:
        hint = did_you_mean(name, tuple(_SPECS)) if isinstance(name, str) else ""
        raise ConfigError(f"unknown controller {name!r}{hint}; "
                          f"choose one of: {', '.join(_SPECS)}")
    return name


def uses_model(names_: Sequence[str]) -> bool:
    """True when one of controllers ``names_`` takes the identified joint model."""
    return any(get(n).uses_model for n in names_)


def get(name: str) -> ControllerSpec:
    """The spec of controller ``name`` (:func:`check_name` first)."""
    return _SPECS[check_name(name)]


class _NameView(Sequence):
    """The registered names as a live sequence, equal to the tuple of them."""

    def __getitem__(self, i):
        return names()[i]

    def __len__(self) -> int:
        return len(_SPECS)

    def __eq__(self, other: object) -> bool:
        return tuple(self) == (tuple(other) if isinstance(other, Sequence) else other)

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        return repr(names())


class _SpecView(Mapping):
    """name → one attribute of its spec, live."""

    def __init__(self, attr: str):
        self._attr = attr

    def __getitem__(self, name: str) -> Any:
        if name not in _SPECS:
            raise KeyError(name)
        return getattr(_SPECS[name], self._attr)

    def __iter__(self) -> Iterator[str]:
        return iter(names())

    def __len__(self) -> int:
        return len(_SPECS)


CONTROLLER_NAMES: Sequence[str] = _NameView()
CONTROLLERS: Mapping[str, type] = _SpecView("controller_cls")
GAINS_CLASSES: Mapping[str, type] = _SpecView("gains_cls")

for _module in (pid, hlpid, pidff, ipid, ipid2, adrc):
    register(_module.SPEC)


def make_controller(name: str, gains: Any = None, **kw: Any) -> JointController:
    """Build controller ``name`` with ``gains`` (its gains dataclass, a dict, or None).

    A dict is passed as ``GainsCls(**gains)`` (unknown keys raise :class:`ConfigError`).
    Extra keywords go to the constructor; ``model=`` is dropped for a controller that
    takes no model (:attr:`ControllerSpec.uses_model`), so callers may pass it to all.
    """
    spec = get(name)
    gains_cls = spec.gains_cls
    if isinstance(gains, Mapping):
        try:
            gains = gains_cls(**gains)
        except TypeError as exc:
            raise ConfigError(f"bad gains for controller {name!r}: {exc}") from exc
    elif gains is not None and type(gains) is not gains_cls:
        raise ConfigError(f"gains for controller {name!r} must be a {gains_cls.__name__} or a "
                          f"dict, not {type(gains).__name__}")
    if not spec.uses_model:
        kw.pop("model", None)
    try:
        return spec.controller_cls(gains, **kw)
    except TypeError as exc:
        raise ConfigError(f"bad arguments for controller {name!r}: {exc}") from exc
