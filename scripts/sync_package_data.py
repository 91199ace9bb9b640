"""Copy the top-level ``models/`` and ``gaits/`` into the package (``rh2_sim/resources``).

Usage: ``python scripts/sync_package_data.py [--check]``. Every file is copied and a
package file without a top-level original is removed, so a wheel ships exactly the
repository's models and scenarios. ``--check`` writes nothing and exits 1 if a copy
differs. ``scripts/generate_models.py`` runs this too.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from rh2_sim.resources.sync import sync_package_data

REPO = Path(__file__).resolve().parents[1]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="compare, do not write")
    args = parser.parse_args(argv)
    lines = sync_package_data(REPO, check=args.check)
    for line in lines:
        print(line, file=sys.stderr if args.check else sys.stdout)
    return 1 if args.check and lines else 0


if __name__ == "__main__":
    sys.exit(main())
