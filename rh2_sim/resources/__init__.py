"""The model and scenario files shipped inside the package, and references to them.

A wheel carries copies of the repository's ``models/`` and ``gaits/`` (package data, under
``rh2_sim/resources/``), so every command finds them wherever the package is installed.
The top-level ``models/`` and ``gaits/`` stay the user-facing copies; ``python
scripts/sync_package_data.py`` (also run by ``scripts/generate_models.py``) makes the
package copies equal to them, and ``tests/test_package_data.py`` checks they are.

A shipped file is written into a resolved scenario as a ``package:`` reference
(``package:models/rh2/rh2.urdf``: relative to this directory), which resolves in any
installation and from any working directory.
"""

from __future__ import annotations

from importlib.resources import files
from pathlib import Path

from rh2_sim.errors import ConfigError

__all__ = ["RESOURCES_DIR", "MODELS_DIR", "GAITS_DIR", "PACKAGE_PREFIX", "robot_models_dir",
           "package_ref", "recorded_path", "resolve_path"]

_root = files(__name__)
if not isinstance(_root, Path):  # e.g. a zipped install: the files have no path
    raise ImportError(f"rh2_sim must be installed as files on disk, not in {_root}")
RESOURCES_DIR: Path = _root.resolve()
"""The shipped copies' root (``rh2_sim/resources`` of the installed package)."""
MODELS_DIR: Path = RESOURCES_DIR / "models"
"""Shipped copy of the repository's ``models/`` (one directory per robot)."""
GAITS_DIR: Path = RESOURCES_DIR / "gaits"
"""Shipped copy of the repository's ``gaits/`` (the scenario files)."""
PACKAGE_PREFIX = "package:"
"""Prefix of a path relative to :data:`RESOURCES_DIR` in a scenario file."""


def robot_models_dir(robot: str) -> Path:
    """Shipped ``models/<robot>`` directory."""
    return MODELS_DIR / robot


def package_ref(path: str | Path) -> str | None:
    """``package:<relative path>`` if ``path`` is a shipped file, else ``None``."""
    try:
        rel = Path(path).resolve().relative_to(RESOURCES_DIR)
    except ValueError:
        return None
    return PACKAGE_PREFIX + rel.as_posix()


def recorded_path(path: str | Path) -> str:
    """How a path is written into a resolved scenario or a record: the ``package:``
    reference of a shipped file, else the absolute path (valid from any directory)."""
    return package_ref(path) or str(Path(path).resolve())


def resolve_path(text: str, base_dir: Path | None = None, field: str = "path") -> Path:
    """The file a scenario's path string names: ``package:<rel>`` → the shipped file,
    an absolute path as is, a relative one from ``base_dir`` (the scenario file's
    directory; ``None``: the working directory)."""
    if text.startswith(PACKAGE_PREFIX):
        rel = text[len(PACKAGE_PREFIX):]
        path = (RESOURCES_DIR / rel).resolve()
        if not rel or Path(rel).is_absolute() or not path.is_relative_to(RESOURCES_DIR):
            raise ConfigError(f"{field} {text!r}: a package reference must be "
                              f"'{PACKAGE_PREFIX}<path inside the package data>', e.g. "
                              f"'{PACKAGE_PREFIX}models/rh2/rh2.urdf'")
        return path
    path = Path(text)
    if not path.is_absolute() and base_dir is not None:
        path = base_dir / path
    return path.resolve()
