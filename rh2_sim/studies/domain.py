"""Stable domain of each Table 2 parameter varied alone around nominal (paper Table 2).

Stability criterion (per controller, parameter value): the closed loop of the benchmark
(nominal everything else, the scenario's reference and load, drivers designed on the
nominal actuator) run for ``pre_roll_s + duration_s``

- does not run away (|θ_l| ≤ 100 rad, all states finite), and
- tracks: J_tot = mean|e| / mean|θ_d| ≤ ``j_tot_max`` over the window (default 1: the
  loop follows the reference better than a joint that stays still).

Search, on the factor f = value / nominal and outward from f = 1 on each side:

1. bracket: f = 2, 4, … ``max_factor`` upwards and 1/2, 1/4, … 1/``max_factor``
   downwards, then f = 0 where the parameter may be 0 (delays, friction terms); the first
   unstable point ends the side; no unstable point means the side is capped (the paper's
   128 × nominal, docs/paper-readings.md §11);
2. refine: ``rounds`` times, ``points`` interior points (geometric, linear towards 0) of
   the bracket [last stable, first unstable]; the bracket shrinks by (points + 1)^rounds.

The stable domain is assumed to be one interval around nominal (points outside a first
unstable point are not probed). Delays are quantised to the physics step, so their
resolution is 0.1 ms whatever the refinement. Every probe of one controller and one round
is one multi-fixture MuJoCo model; controllers run in parallel through the executor.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from concurrent.futures import as_completed
from dataclasses import dataclass, field

import numpy as np

from rh2_sim.control import SecondOrderModel
from rh2_sim.errors import ConfigError
from rh2_sim.params import friction_bias_on_purpose, table2_row
from rh2_sim.studies.benchmark import check_names
from rh2_sim.studies.gains import build_controllers
from rh2_sim.studies.joint_case import PHYSICAL, Case, make_case
from rh2_sim.studies.joint_case_batch import simulate_cases

__all__ = ["DomainSearch", "probe", "search_domains", "MAY_BE_ZERO"]

MAY_BE_ZERO = ("T_sc", "T_ca", "C_t", "dC_t", "f_t")
"""Parameters whose physical value may be 0 (probed at f = 0 after the bracket)."""


@dataclass(frozen=True)
class DomainSearch:
    """Settings of the stability-domain search (see module docstring)."""

    controllers: tuple[str, ...] = ("pidff", "ipid")
    symbols: tuple[str, ...] = PHYSICAL
    base: Case = field(default_factory=Case)
    """Nominal case: plant, bus, reference and load of the benchmark scenario."""
    pre_roll_s: float = 1.0
    duration_s: float = 4.0
    j_tot_max: float = 1.0
    max_factor: float = 128.0
    rounds: int = 2
    points: int = 7
    gains: Mapping[str, Mapping] = field(default_factory=dict)
    pidff_model: SecondOrderModel | None = None
    noise_seed: int = 0

    def __post_init__(self) -> None:
        object.__setattr__(self, "controllers", tuple(check_names(list(self.controllers))))
        for s in self.symbols:
            table2_row(s)  # names the valid symbols
        if not self.symbols:
            raise ConfigError("--params: no Table 2 symbol given; choose from: "
                              + ", ".join(PHYSICAL))
        for name, ok, allowed in (
                ("duration_s", 0 < self.duration_s < math.inf, "a number > 0 [s], finite"),
                ("pre_roll_s", 0 <= self.pre_roll_s < math.inf, "a number >= 0 [s], finite"),
                ("j_tot_max", self.j_tot_max > 0, "a number > 0"),
                ("max_factor", self.max_factor >= 2, "a number >= 2"),
                ("rounds", _is_int(self.rounds) and self.rounds >= 0, "an integer >= 0"),
                ("points", _is_int(self.points) and self.points >= 1, "an integer >= 1")):
            if not ok:  # False for NaN too
                raise ConfigError(f"{name} = {getattr(self, name)!r} is invalid; "
                                  f"allowed: {allowed}")


def _is_int(v: object) -> bool:
    return isinstance(v, int) and not isinstance(v, bool)


def probe(search: DomainSearch, controller: str,
          points: Sequence[tuple[str, float]]) -> list[bool]:
    """Stable or not, for each (symbol, factor) with ``controller`` (one MuJoCo model)."""
    with friction_bias_on_purpose():  # |ΔC_t| > C_t is probed on purpose here
        cases = [make_case({s: f * table2_row(s).nominal}, search.base) for s, f in points]
    ctrl = build_controllers([controller], dict(search.gains), search.pidff_model)
    m = simulate_cases(cases, ctrl, [search.noise_seed] * len(cases),
                       pre_roll_s=search.pre_roll_s, duration_s=search.duration_s)
    return list(~m.diverged[0] & (m.j_tot[0] <= search.j_tot_max))


def _bracket_factors(search: DomainSearch, symbol: str, side: int) -> list[float]:
    k = int(round(np.log2(search.max_factor)))
    out = [2.0 ** (side * i) for i in range(1, k + 1)]
    if side < 0 and symbol in MAY_BE_ZERO:
        out.append(0.0)
    return out


def _interior(lo: float, hi: float, n: int) -> list[float]:
    t = np.arange(1, n + 1) / (n + 1)
    if lo > 0 and hi > 0:
        return list(lo * (hi / lo) ** t)
    return list(lo + (hi - lo) * t)


class _Count:
    """Probes done and (an upper bound of) the probes to run, reported to ``on_probes``."""

    def __init__(self, total: int, on_probes: Callable[[int, int], None] | None):
        self.done, self.total, self.on_probes = 0, total, on_probes

    def add(self, done: int = 0, fewer: int = 0) -> None:
        self.done += done
        self.total -= fewer
        if self.on_probes is not None:
            self.on_probes(self.done, self.total)


def _run(executor, search, jobs: dict, count: _Count) -> dict:
    """``jobs``: controller → list of (symbol, factor); returns the same keys → stable flags."""
    futures = {executor.submit(probe, search, c, pts): c for c, pts in jobs.items() if pts}
    for f in as_completed(futures):
        count.add(done=len(jobs[futures[f]]))
    return {c: f.result() for f, c in futures.items()}


def _bracket_jobs(search: DomainSearch) -> dict[str, list[tuple[str, float]]]:
    """The first probes: per controller, the nominal and every octave out to the cap."""
    sides = [(s, side) for s in search.symbols for side in (-1, 1)]
    return {c: [(s, 1.0) for s in search.symbols[:1]] +
            [(s, f) for s, side in sides for f in _bracket_factors(search, s, side)]
            for c in search.controllers}


def probe_recording_bytes(search: DomainSearch) -> float:
    """Memory one probe of the bracketing phase fills [bytes]: the closed-loop recording of
    its cases (one MuJoCo model, one row each) over ``pre_roll_s + duration_s``."""
    from rh2_sim.simulation.recording import Recording

    n_case = max(len(v) for v in _bracket_jobs(search).values())
    n_tick = (search.pre_roll_s + search.duration_s) / search.base.bus.cycle_s
    return Recording.bytes_for(n_tick, n_case)


def search_domains(search: DomainSearch, executor,
                   on_probes: Callable[[int, int], None] | None = None) -> dict:
    """Per controller and symbol: ``{"nominal_stable", "lower", "upper", "lower_capped",
    "upper_capped", "lower_unstable", "upper_unstable"}`` (values in SI units; ``*_unstable``
    is the nearest unstable value found, None if capped).

    ``on_probes(done, total)`` is called as probes finish (``total``: an upper bound of all
    the probes, lowered as refinement rounds turn out smaller)."""
    sides = [(s, side) for s in search.symbols for side in (-1, 1)]
    jobs = _bracket_jobs(search)
    per_round = len(search.controllers) * len(sides) * search.points
    count = _Count(sum(map(len, jobs.values())) + search.rounds * per_round, on_probes)
    flags = _run(executor, search, jobs, count)
    state = {}
    for c in search.controllers:
        it = iter(flags[c])
        nominal_ok = next(it)
        for s, side in sides:
            stable_f, unstable_f = 1.0, None
            for f in _bracket_factors(search, s, side):
                ok = next(it)
                if unstable_f is None and ok:
                    stable_f = f
                elif unstable_f is None:
                    unstable_f = f
            state[c, s, side] = [stable_f, unstable_f, nominal_ok]
    for _ in range(search.rounds):
        jobs = {c: [] for c in search.controllers}
        for (c, s, _side), (fs, fu, ok) in state.items():
            if ok and fu is not None:
                jobs[c] += [(s, f) for f in _interior(fs, fu, search.points)]
        count.add(fewer=per_round - sum(map(len, jobs.values())))
        flags = {c: iter(v) for c, v in _run(executor, search, jobs, count).items()}
        for (c, _s, _side), st in state.items():
            if not (st[2] and st[1] is not None):
                continue
            pts = _interior(st[0], st[1], search.points)
            oks = [next(flags[c]) for _ in pts]
            for f, ok in zip(pts, oks, strict=True):  # outward from the stable end
                if not ok:
                    st[1] = f
                    break
                st[0] = f
    return _collect(search, state)


def _collect(search: DomainSearch, state: dict) -> dict:
    with friction_bias_on_purpose():  # |ΔC_t| > C_t was probed on purpose
        return _bounds(search, state)


def _bounds(search: DomainSearch, state: dict) -> dict:
    out: dict = {}
    for (c, s, side), (fs, fu, ok) in state.items():
        nominal = table2_row(s).nominal
        entry = out.setdefault(c, {}).setdefault(s, {"nominal_stable": bool(ok)})
        key = "upper" if side > 0 else "lower"
        entry[key] = 0.0 + float(make_case({s: fs * nominal}, search.base).values()[s]) if ok \
            else None
        entry[f"{key}_capped"] = bool(ok and fu is None)
        entry[f"{key}_unstable"] = None if fu is None or not ok \
            else float(make_case({s: fu * nominal}, search.base).values()[s])
    for c in out:  # value order (ΔC_t's nominal is negative: its "upper" factor is lower)
        for e in out[c].values():
            if e["lower"] is not None and e["upper"] is not None and e["lower"] > e["upper"]:
                for a, b in (("lower", "upper"), ("lower_capped", "upper_capped"),
                             ("lower_unstable", "upper_unstable")):
                    e[a], e[b] = e[b], e[a]
    return out
