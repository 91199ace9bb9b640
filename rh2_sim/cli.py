"""The ``rh2-sim`` command line: a thin dispatcher over :mod:`rh2_sim.commands`.

Each subcommand lives in its own module ``rh2_sim.commands.<name>`` exposing
``add_arguments(parser)`` and ``run(args) -> int``; modules are imported only when their
subcommand runs, so ``rh2-sim --help`` stays fast. Shared options (``--scenario``,
``--controllers``, ``--no-progress``) come from :mod:`rh2_sim.commands.options`.

Exit status: 0 done; 2 bad input (an :class:`rh2_sim.errors.Rh2SimError`, one line, nothing
written); 1 an operating-system error (disk full, permissions), one line; 3 a requested run
fell or diverged (``walk``: results written and marked); 130 interrupted. ``--debug``
(before or after the subcommand) shows the traceback instead of the one line. However a
command ends, the output paths it claimed (:mod:`rh2_sim.claims`) are released.
"""

from __future__ import annotations

import argparse
import importlib
import sys

from rh2_sim import __version__
from rh2_sim.errors import Rh2SimError

__all__ = ["COMMANDS", "main", "build_parser"]

COMMANDS: dict[str, str] = {
    "walk": "Simulate the humanoid step in closed loop, per-joint tracking (paper Sec. 5.2)",
    "view": "Open a Rerun recording (native viewer with a display, else web on 127.0.0.1)",
    "plan": "Plan a ZMP-stable step and whole-body IK joint references (paper Sec. 5.2)",
    "model": "Check the RH-2 robot model: mass, CoM, joint limits, actuator sizing margins",
    "joint": "Simulate the one-joint benchmark (paper Sec. 4-5.1) and compare controllers",
    "tune": "SQP-tune the controllers' gains on a benchmark scenario; identify PID+FF's model",
    "domain": "Stable domain of each Table 2 parameter per controller (paper Table 2)",
    "montecarlo": "Monte Carlo robustness study of the joint controllers (paper Fig. 6)",
    "walk-study": "Many walks of one scenario over actuator, bus and robot spread, batched",
}
"""Subcommand name -> one-line help; the module is ``rh2_sim.commands.<name>`` (``-`` read as
``_``)."""


_DEBUG_HELP = "show the traceback on errors instead of one line"


def _module(name: str):
    return importlib.import_module(f"rh2_sim.commands.{name.replace('-', '_')}")


def build_parser(argv: list[str] | None = None) -> argparse.ArgumentParser:
    """The top-level parser; only the chosen subcommand's module is imported."""
    parser = argparse.ArgumentParser(
        prog="rh2-sim",
        description="Joint motion control of the RH-2 humanoid under real actuator effects.",
        epilog="exit status: 0 done, 2 bad input (nothing written), 1 operating-system error, "
               "3 a walk in which a requested controller fell or diverged (runs written), "
               "130 interrupted",
    )
    parser.add_argument("--version", action="version", version=f"rh2-sim {__version__}")
    parser.add_argument("--debug", action="store_true", help=_DEBUG_HELP)
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    chosen = next((a for a in (argv or []) if a in COMMANDS), None)
    for name, help_text in COMMANDS.items():
        p = sub.add_parser(name, help=help_text, description=help_text)
        if name == chosen:
            _module(name).add_arguments(p)
            # also after the subcommand; SUPPRESS keeps a --debug given before it
            p.add_argument("--debug", action="store_true", default=argparse.SUPPRESS,
                           help=_DEBUG_HELP)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Entry point of the console script; returns the exit status."""
    argv = sys.argv[1:] if argv is None else list(argv)
    parser = build_parser(argv)
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help()
        return 0
    args.argv = ["rh2-sim", *argv]  # the provenance block's command line (rh2_sim.provenance)
    try:
        return int(_module(args.command).run(args) or 0)
    except Rh2SimError as exc:
        if args.debug:
            raise
        print(f"rh2-sim {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:  # disk full, permissions changed mid-run, ...
        if args.debug:
            raise
        where = f": {exc.filename!r}" if exc.filename else ""
        print(f"rh2-sim {args.command}: error: {exc.strerror or exc}{where}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print(f"rh2-sim {args.command}: interrupted", file=sys.stderr)
        return 130
    finally:  # a command that stopped early still frees the --out it claimed
        from rh2_sim.claims import release_all

        release_all()


if __name__ == "__main__":
    sys.exit(main())
