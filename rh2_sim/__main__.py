"""``python -m rh2_sim``: the ``rh2-sim`` command (same subcommands, options and exit codes)."""

import sys

from rh2_sim.cli import main

if __name__ == "__main__":
    sys.exit(main())
