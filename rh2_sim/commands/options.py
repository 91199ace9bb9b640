"""The options every command spells the same way: ``--scenario``, ``--controllers``,
``--no-progress``; and the help layout (defaults shown as ``(default: X)``).

``--controller`` stays an alias of ``--controllers`` (older scripts and docs use it). The
step commands (``walk``, ``plan``) also take the scenario as a positional shorthand.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from rh2_sim.errors import ConfigError

__all__ = ["add_scenario", "add_controllers", "add_no_progress", "controller_names",
           "scenario_arg", "DEFAULT_HELP_SUFFIX", "add_thermal_arguments", "thermal_conditions"]

DEFAULT_HELP_SUFFIX = "(default: "
"""How every option's help shows its default: ``... (default: X)`` at the end."""


def add_scenario(parser: argparse.ArgumentParser, default: str | Path, choices: str, *,
                 positional: bool = False) -> None:
    """``--scenario`` (``choices``: what it accepts); with ``positional`` the scenario may
    also be given as the first argument (read it back with :func:`scenario_arg`)."""
    help_text = f"{choices} (default: {default})"
    option_default: str | Path | None = default
    if positional:
        parser.add_argument("scenario_pos", nargs="?", default=None, metavar="SCENARIO",
                            help="shorthand for --scenario SCENARIO")
        parser.set_defaults(scenario_default=default)
        option_default = None
    parser.add_argument("--scenario", default=option_default, metavar="SCENARIO", help=help_text)


def scenario_arg(args: argparse.Namespace) -> str | Path:
    """The scenario of a command with a positional shorthand: ``--scenario`` or the
    positional one (not both, unless equal), else the default."""
    pos, opt = getattr(args, "scenario_pos", None), args.scenario
    if pos is not None and opt is not None and str(pos) != str(opt):
        raise ConfigError(f"scenario given twice ({str(pos)!r} and --scenario {str(opt)!r}); "
                          f"give one")
    return pos if pos is not None else opt if opt is not None else args.scenario_default


def add_controllers(parser: argparse.ArgumentParser, default: str | None, *,
                    tunable_only: bool = False, note: str = "",
                    default_text: str | None = None) -> None:
    """``--controllers all | NAME[,NAME]`` (alias ``--controller``).

    The names and the one-line descriptions in the help are the registered controllers
    (:mod:`rh2_sim.control.registry`); ``tunable_only``: those with gains to tune (the
    others are named as having none). ``default_text`` shows a ``None`` default."""
    from rh2_sim.control.registry import specs

    chosen = [s for s in specs() if s.tunable or not tunable_only]
    choices = ", ".join(s.name for s in chosen)
    if tunable_only:
        fixed = [s.name for s in specs() if not s.tunable]
        if fixed:
            choices += f"; {', '.join(fixed)} {'has' if len(fixed) == 1 else 'have'} no gains"
    if note:
        choices += f"; {note}"
    parser.add_argument("--controllers", "--controller", dest="controllers", default=default,
                        metavar="NAMES",
                        help=f"all, or comma-separated names of: {choices} "
                             f"(default: {default_text or default})")
    listing = "; ".join(f"{s.name}: {s.description}" for s in chosen)
    parser.epilog = f"{parser.epilog.rstrip('.')}. " if parser.epilog else ""
    parser.epilog += f"Controllers: {listing}."


def controller_names(text: str) -> tuple[str, ...]:
    """``all`` (every registered controller) or a comma-separated list, checked (one line
    naming a bad name)."""
    from rh2_sim.control.registry import names
    from rh2_sim.studies.benchmark import check_names

    if text.strip() == "all":
        return names()
    return check_names([n.strip() for n in text.split(",") if n.strip()])


def add_study_execution(parser: argparse.ArgumentParser, default_out: str) -> None:
    """``--workers``, ``--scheduler``, ``--out``, ``--resume``: where a batched study runs
    and writes (``montecarlo``, ``walk-study``); ``default_out``: the default run directory
    as shown in ``--help``."""
    parser.add_argument("--workers", type=int, default=None,
                        help="local processes (default: all cores)")
    parser.add_argument("--scheduler", default=None,
                        help="Dask scheduler address tcp://host:8786, needs rh2-sim[cluster] "
                             "(default: none, local processes)")
    parser.add_argument("--out", type=Path, default=None, metavar="DIR",
                        help=f"run directory (default: {default_out})")
    parser.add_argument("--resume", action="store_true",
                        help="finish the interrupted study in --out")


def add_no_progress(parser: argparse.ArgumentParser) -> None:
    """``--no-progress``: no progress bar (it is drawn on stderr, only on a terminal)."""
    parser.add_argument("--no-progress", action="store_true",
                        help="no progress bar (one is drawn on stderr only when it is a "
                             "terminal)")


def add_thermal_arguments(parser: argparse.ArgumentParser) -> None:
    """``--thermal``, ``--ambient-c``, ``--initial-temperature-c`` (issue 17)."""
    parser.add_argument("--thermal", choices=("off", "on"), default=None,
                        help="winding-temperature model of every motor (docs/plant.md) "
                             "(default: off, on when a temperature below is given)")
    parser.add_argument("--ambient-c", type=float, default=None, metavar="C",
                        help="ambient temperature [°C] of the thermal model (default: 25)")
    parser.add_argument("--initial-temperature-c", type=float, default=None, metavar="C",
                        help="winding and housing temperature at t = 0 [°C] (default: the "
                             "ambient)")


def thermal_conditions(args: argparse.Namespace):
    """The :class:`~rh2_sim.params.thermal.ThermalConditions` the options ask for, or
    ``None`` (the model off); a one-line ConfigError for a contradiction or a bad value."""
    from rh2_sim.errors import ConfigError
    from rh2_sim.params.thermal import ThermalConditions

    given = args.ambient_c is not None or args.initial_temperature_c is not None
    if args.thermal == "off":
        if given:
            raise ConfigError("--thermal off contradicts --ambient-c/--initial-temperature-c;"
                              " drop one")
        return None
    if args.thermal is None and not given:
        return None
    return ThermalConditions(ambient_c=25.0 if args.ambient_c is None else args.ambient_c,
                             initial_temperature_c=args.initial_temperature_c)
