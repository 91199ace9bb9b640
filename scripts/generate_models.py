"""Generate every registered robot's ``models/<name>/``: URDF, scene.xml, robot MJCF, README.md.

Usage: ``python scripts/generate_models.py [--check] [--robot NAME]`` (default: every
robot of the registry, ``rh2_sim.robot.ROBOTS``).
The MJCF carries the joint drives (``rh2_sim.plant.add_joint_drive``) built from
``models/<robot>/actuators.toml`` with the default bus (``rh2_sim.params.BusParams()``).
Every file goes to the top-level ``models/`` and to the package's copy
(``rh2_sim/resources``, what an installed ``rh2-sim`` reads): first the top-level
``models/`` and ``gaits/`` are copied into the package (``scripts/sync_package_data.py``),
so edited hand-written files (actuators, gains) are what the generation reads.
``--check`` writes nothing and exits 1 if a committed file differs from what would be
generated, or a package copy from its top-level original.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from rh2_sim.plant import add_joint_drive
from rh2_sim.resources import RESOURCES_DIR
from rh2_sim.resources.sync import source_resources_dir, sync_package_data
from rh2_sim.robot.generate import generated_files
from rh2_sim.robot.registry import ROBOT_NAMES

REPO = Path(__file__).resolve().parents[1]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="compare, do not write")
    parser.add_argument("--robot", choices=ROBOT_NAMES, default=None,
                        help="only this robot's files (default: every robot)")
    args = parser.parse_args(argv)
    if RESOURCES_DIR != source_resources_dir(REPO).resolve():
        print(f"rh2_sim is imported from {RESOURCES_DIR.parent}, not from this checkout: "
              f"use PYTHONPATH={REPO} or pip install -e {REPO}", file=sys.stderr)
        return 2
    if not args.check:
        for line in sync_package_data(REPO):
            print(line)
    stale = []
    files = {}
    for robot in (args.robot,) if args.robot else ROBOT_NAMES:
        files.update(generated_files(add_joint_drive, robot))
    for package_path, text in files.items():
        for path in (REPO / package_path.relative_to(RESOURCES_DIR), package_path):
            current = path.read_text() if path.exists() else None
            if current == text:
                continue
            stale.append(path)
            if not args.check:
                path.parent.mkdir(parents=True, exist_ok=True)
                path.write_text(text)
                print(f"wrote {path}")
    if args.check:
        differing = sync_package_data(REPO, check=True)
        for line in differing:
            print(line, file=sys.stderr)
        if stale:
            print("out of date: " + ", ".join(map(str, stale)), file=sys.stderr)
        return 1 if stale or differing else 0
    return 0


if __name__ == "__main__":
    sys.exit(main())
