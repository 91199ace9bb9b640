"""``rh2-sim view FILE.rrd``: open a Rerun recording (native viewer with a display, else
the web viewer bound to 127.0.0.1)."""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
from pathlib import Path

__all__ = ["add_arguments", "run", "viewer_command"]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("recording", type=Path, metavar="FILE.rrd",
                        help="a Rerun recording written by `rh2-sim walk --rerun FILE.rrd`")
    parser.add_argument("--web", action="store_true",
                        help="use the web viewer even when a display exists")
    parser.add_argument("--port", type=int, default=9090, help="web viewer port (default: 9090)")


def viewer_command(recording: Path, web: bool, port: int) -> list[str]:
    """The ``python -m rerun`` command line that opens ``recording``."""
    display = bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))
    cmd = [sys.executable, "-m", "rerun", str(recording)]
    if web or not display:
        cmd += ["--web-viewer", "--bind", "127.0.0.1", "--web-viewer-port", str(port)]
    return cmd


def run(args: argparse.Namespace) -> int:
    from rh2_sim.errors import ConfigError

    rec = args.recording
    if rec.suffix != ".rrd":
        raise ConfigError(f"{str(rec)!r} is not a Rerun recording: `rh2-sim view` needs the "
                          f".rrd file that `rh2-sim walk --rerun FILE.rrd` writes")
    if not rec.is_file():
        raise ConfigError(f"no such recording: {str(rec)!r}"
                          + (" (it is a directory)" if rec.is_dir() else ""))
    cmd = viewer_command(args.recording, args.web, args.port)
    print(" ".join(cmd))
    return subprocess.call(cmd)
