"""Generate ``models/rh2/`` and ``models/talos/``: URDF, scene.xml, robot MJCF, README.md.

Usage: ``python scripts/generate_models.py [--check] [--robot rh2|talos]`` (default: both).
The MJCF carries the joint drives (``rh2_sim.plant.add_joint_drive``) built from
``models/<robot>/actuators.toml`` with the default bus (``rh2_sim.params.BusParams()``).
``--check`` writes nothing and exits 1 if a committed file differs from what would be
generated.
"""

from __future__ import annotations

import argparse
import sys

from rh2_sim.plant import add_joint_drive
from rh2_sim.robot.generate import ROBOTS, generated_files


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="compare, do not write")
    parser.add_argument("--robot", choices=ROBOTS, default=None,
                        help="only this robot's files (default: every robot)")
    args = parser.parse_args(argv)
    stale = []
    files = {}
    for robot in (args.robot,) if args.robot else ROBOTS:
        files.update(generated_files(add_joint_drive, robot))
    for path, text in files.items():
        current = path.read_text() if path.exists() else None
        if current == text:
            continue
        stale.append(path)
        if not args.check:
            path.write_text(text)
            print(f"wrote {path}")
    if args.check and stale:
        print("out of date: " + ", ".join(map(str, stale)), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
