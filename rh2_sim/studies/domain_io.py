"""Reading a ``rh2-sim domain`` summary back as Monte Carlo bounds."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from rh2_sim.errors import ConfigError
from rh2_sim.studies.joint_case import PHYSICAL

__all__ = ["bounds_from_domain_summary"]


def bounds_from_domain_summary(path: str | Path, controllers=None) -> dict:
    """Intersection over ``controllers`` (default: all in the file) of their stable domains,
    for the twelve physical parameters [SI units]."""
    try:
        data = json.loads(Path(path).read_text("utf-8"))
        result = data["controllers"]
    except (OSError, ValueError, KeyError) as exc:
        raise ConfigError(f"{str(path)!r} is not a `rh2-sim domain` summary.json: {exc}") \
            from exc
    if not isinstance(result, dict):
        raise ConfigError(f"{str(path)!r} is not a `rh2-sim domain` summary.json: "
                          f"'controllers' is {result!r}, not a table")
    names = list(result) if controllers is None else list(controllers)
    bounds = {}
    for s in PHYSICAL:
        los, his = [], []
        for c in names:
            e: Any = result.get(c, {})
            e = e.get(s) if isinstance(e, dict) else None
            try:
                stable, lower, upper = e["nominal_stable"], float(e["lower"]), float(e["upper"])
            except (TypeError, KeyError, ValueError) as exc:
                raise ConfigError(f"{str(path)!r}: no stable domain of {s} for {c!r}") from exc
            if not stable:
                raise ConfigError(f"{str(path)!r}: no stable domain of {s} for {c!r}")
            los.append(lower)
            his.append(upper)
        bounds[s] = (max(los), min(his))
    return bounds
