"""Keep the package copies of ``models/`` and ``gaits/`` equal to the repository's.

Generic on purpose: every file under the two top-level directories is copied (whatever
the model generation or a user adds), and a package file with no top-level original is
removed. Hidden files and ``__pycache__`` are not data and are ignored.
"""

from __future__ import annotations

import shutil
from pathlib import Path

__all__ = ["SHIPPED_DIRS", "data_files", "tree_differences", "sync_tree",
           "source_resources_dir", "sync_package_data"]

SHIPPED_DIRS = ("models", "gaits")
"""Top-level directories shipped inside the package (same names under ``resources/``)."""


def data_files(root: Path) -> set[Path]:
    """Every data file under ``root``, relative to it (empty if ``root`` is missing)."""
    if not root.is_dir():
        return set()
    return {p.relative_to(root) for p in root.rglob("*")
            if p.is_file() and not any(part.startswith(".") or part == "__pycache__"
                                       for part in p.relative_to(root).parts)}


def tree_differences(src: Path, dst: Path) -> list[str]:
    """Files that differ between ``src`` and ``dst``: missing on one side or other bytes."""
    a, b = data_files(src), data_files(dst)
    out = [f"{dst / r} is missing" for r in sorted(a - b)]
    out += [f"{dst / r} has no original {src / r}" for r in sorted(b - a)]
    out += [f"{dst / r} differs from {src / r}" for r in sorted(a & b)
            if (src / r).read_bytes() != (dst / r).read_bytes()]
    return out


def sync_tree(src: Path, dst: Path) -> list[Path]:
    """Make ``dst`` a copy of ``src``'s data files; return the files written or removed."""
    if not src.is_dir():
        raise FileNotFoundError(f"no directory {src}")
    changed = []
    wanted = data_files(src)
    for rel in sorted(data_files(dst) - wanted):
        (dst / rel).unlink()
        changed.append(dst / rel)
    for rel in sorted(wanted):
        target = dst / rel
        data = (src / rel).read_bytes()
        if target.is_file() and target.read_bytes() == data:
            continue
        target.parent.mkdir(parents=True, exist_ok=True)
        tmp = target.with_name(f".{target.name}.tmp")
        tmp.write_bytes(data)
        shutil.copymode(src / rel, tmp)
        tmp.replace(target)
        changed.append(target)
    for d in sorted((p for p in dst.rglob("*") if p.is_dir()), reverse=True):
        if not any(d.iterdir()):
            d.rmdir()
    return changed


def source_resources_dir(repo: Path) -> Path:
    """The package copies' directory in the source checkout ``repo``."""
    return repo / "rh2_sim" / "resources"


def sync_package_data(repo: Path, check: bool = False) -> list[str]:
    """Copy ``repo/models`` and ``repo/gaits`` into the checkout's package
    (``repo/rh2_sim/resources``); with ``check`` write nothing. Returns one line per file
    changed (or, checking, differing)."""
    resources = source_resources_dir(repo)
    out = []
    for name in SHIPPED_DIRS:
        if check:
            out += tree_differences(repo / name, resources / name)
        else:
            out += [f"wrote {p}" if p.exists() else f"removed {p}"
                    for p in sync_tree(repo / name, resources / name)]
    return out
