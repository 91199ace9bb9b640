"""Push recovery: the largest 0.1 s push on the trunk a walk survives, found by bisection.

One command::

    python scripts/push_recovery.py [--gait gaits/acyclic_step.toml] [--step N]
        [--directions +y,+x] [--phases single,double] [--stabilizer on,off]
        [--tolerance-n 2] [--max-force-n 400] [--after-s 1.0] [--criterion detector|topple]
        [--scan-n F1,F2,...] [--out DIR]

For every direction × phase × stabilizer setting it simulates the gait (i-PID, the
scenario's seed; the plan computed once and reused) with one push of force F [N] for
``PUSH_DURATION_S`` = 0.1 s (impulse F·0.1 s) on the trunk, centred on the middle of

- ``single``: the N-th single support (``--step``; default the 5th, or the last when the
  gait has fewer; the paper's step has one, t = 1.3–1.8 s),
- ``double``: the double support right after it (the landing of that footstep),

and stops the walk ``--after-s`` after the push ends (``run_walk(stop_s=)``: the same ticks
as the whole walk up to there). The verdict is the walk's fall detector
(:func:`rh2_sim.walk.detect_fall`: trunk tilt > 10°, a stance sole sliding > 5 mm, a body
other than a sole touching the floor) or a divergence; with ``--criterion topple`` the same
without the stance slip, and a trunk still tilted more than 3° at the stop counts as a fall
(not recovered). F = 0 is run first: a walk that
falls without a push has no push limit (reported as such). Then F = ``--max-force-n``: if
survived, the limit is reported as at least that; otherwise bisection on [0, max] until the
bracket [largest survived, smallest fallen] is narrower than ``--tolerance-n``. Bisection
assumes survival is monotone in F; every evaluated force and its verdict is kept in the
JSON so a non-monotone case can be seen.

Each result is compared with the capture-point bound m·ω·d [N·s] (m the simulated robot's
mass, ω = √(g/z_c) with z_c the plan's mean CoM height above the soles, d the distance from
the stance sole's frame to its edge in the push's direction: the half width for a lateral
push, the distance to the toe for a forward one). In double support the distance to the
edge of the planned support polygon (both soles) from the planned CoM is printed too.

Writes ``summary.json`` and ``table.md`` into ``--out`` (a run directory, written
atomically: nothing appears unless the study finished) and prints the table; one progress
line per walk. Bad options are refused in one line (exit 2) before any simulation.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

PUSH_DURATION_S = 0.1
"""How long each push acts [s] (impulse = F · this)."""
PUSH_BODY = "trunk"
GRAVITY_M_S2 = 9.81
DIRECTIONS: dict[str, tuple[float, float, float]] = {
    "+y": (0.0, 1.0, 0.0), "-y": (0.0, -1.0, 0.0),
    "+x": (1.0, 0.0, 0.0), "-x": (-1.0, 0.0, 0.0)}
"""Push directions (world frame unit vectors) by name: ±y lateral, ±x forward/backward."""
PHASES = ("single", "double")
STABILIZER = {"on": True, "off": False}
CRITERIA = ("detector", "topple")
"""Fall verdicts: the walk's fall detector, or ``topple``: it without its stance-slip
criterion, and the trunk back within :data:`RECOVERED_TILT_DEG` at the walk's stop."""
RECOVERED_TILT_DEG = 3.0
"""``topple``: a walk whose trunk is still tilted more than this at its stop [deg] has not
recovered (unpushed, the walks here tilt at most 0.6° with the stabilizer, 2.1° without)."""


# --- pure parts (tested in tests/walk/test_push_recovery.py) ---------------------------

def capture_point_bound_n_s(mass_kg: float, com_height_m: float, distance_m: float,
                            gravity_m_s2: float = GRAVITY_M_S2) -> float:
    """The capture-point bound m·ω·d [N·s], ω = √(g/z_c): the impulse that puts the
    instantaneous capture point ξ = c + ċ/ω of a LIPM standing with its CoM above the
    sole's frame at distance d, i.e. at the support's edge (Δċ = J/m, Δξ = J/(m ω))."""
    for name, v in (("mass_kg", mass_kg), ("com_height_m", com_height_m),
                    ("gravity_m_s2", gravity_m_s2)):
        if not (math.isfinite(v) and v > 0):
            raise ValueError(f"{name} = {v!r}: must be a finite number > 0")
    if not (math.isfinite(distance_m) and distance_m >= 0):
        raise ValueError(f"distance_m = {distance_m!r}: must be a finite number >= 0")
    return mass_kg * math.sqrt(gravity_m_s2 / com_height_m) * distance_m


def ray_to_polygon_edge_m(point_m: np.ndarray, direction: np.ndarray,
                          vertices_m: np.ndarray) -> float:
    """Distance [m] from ``point_m`` (inside the convex polygon ``vertices_m``, (n, 2), in
    order) along the unit vector ``direction`` (2,) to the polygon's edge."""
    p, u, v = (np.asarray(a, dtype=float) for a in (point_m, direction, vertices_m))
    centre = v.mean(axis=0)
    best = math.inf
    for a, b in zip(v, np.roll(v, -1, axis=0), strict=True):
        n = np.array([b[1] - a[1], a[0] - b[0]])
        if n @ (a - centre) < 0:
            n = -n  # outward
        if n @ u > 1e-12:
            best = min(best, float(n @ (a - p)) / float(n @ u))
    return best


def verdict(fell: bool, message: str, final_tilt_deg: float, stop_s: float,
            criterion: str) -> tuple[bool, str]:
    """(fell, why) of a walk: the detector's (``fell``, ``message``), and for ``topple``
    also a trunk still tilted more than :data:`RECOVERED_TILT_DEG` [deg] at its last tick
    (``stop_s`` [s])."""
    if criterion == "topple" and not fell and final_tilt_deg > RECOVERED_TILT_DEG:
        return True, (f"not recovered: trunk tilt {final_tilt_deg:.2f}° at the stop "
                      f"t = {stop_s:.4f} s (limit {RECOVERED_TILT_DEG:g}°)")
    return fell, message


@dataclass(frozen=True)
class Bisection:
    """Outcome of :func:`largest_survived`: the largest force survived and the smallest
    that fell [N] (``None`` when none did), and every (force, survived) evaluated in order."""

    survived_n: float
    fell_n: float | None
    evaluations: tuple[tuple[float, bool], ...]

    @property
    def bracketed(self) -> bool:
        return self.fell_n is not None


def largest_survived(survives: Callable[[float], bool], max_n: float,
                     tolerance_n: float) -> Bisection:
    """Largest F in [0, ``max_n``] with ``survives(F)``, by bisection to ``tolerance_n``
    [N], ``survives(0)`` taken as true (the caller checks it). ``survives(max_n)`` is
    evaluated first: if true the result is ``max_n`` with no fall found."""
    if not (tolerance_n > 0 and max_n > tolerance_n):
        raise ValueError(f"need 0 < tolerance_n ({tolerance_n}) < max_n ({max_n})")
    evals: list[tuple[float, bool]] = []

    def check(f: float) -> bool:
        ok = bool(survives(f))
        evals.append((f, ok))
        return ok

    if check(max_n):
        return Bisection(max_n, None, tuple(evals))
    lo, hi = 0.0, max_n
    while hi - lo > tolerance_n:
        mid = 0.5 * (lo + hi)
        if check(mid):
            lo = mid
        else:
            hi = mid
    return Bisection(lo, hi, tuple(evals))


# --- options ---------------------------------------------------------------------------

class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # one line, exit 2 (argparse prints usage too)
        print(f"push_recovery.py: error: {message}", file=sys.stderr)
        raise SystemExit(2)


def _choices(name: str, allowed: tuple[str, ...]) -> Callable[[str], tuple[str, ...]]:
    def parse(text: str) -> tuple[str, ...]:
        items = tuple(s.strip() for s in text.split(",") if s.strip())
        bad = [s for s in items if s not in allowed]
        if not items or bad or len(set(items)) != len(items):
            raise argparse.ArgumentTypeError(
                f"{name} {text!r}: a comma-separated list of distinct values of "
                f"{', '.join(allowed)}")
        return items
    parse.__name__ = name
    return parse


def _positive(name: str) -> Callable[[str], float]:
    def parse(text: str) -> float:
        try:
            v = float(text)
        except ValueError:
            v = math.nan
        if not (math.isfinite(v) and v > 0):
            raise argparse.ArgumentTypeError(f"{name} {text!r}: a finite number > 0")
        return v
    parse.__name__ = name
    return parse


def _forces(text: str) -> tuple[float, ...]:
    parse = _positive("--scan-n")
    items = tuple(parse(t) for t in text.split(",") if t.strip())
    if not items or len(set(items)) != len(items):
        raise argparse.ArgumentTypeError(f"--scan-n {text!r}: a comma-separated list of "
                                         "distinct finite forces > 0 [N]")
    return tuple(sorted(items))


def _step(text: str) -> int:
    if not text.isdigit() or int(text) < 1:
        raise argparse.ArgumentTypeError(f"--step {text!r}: an integer >= 1")
    return int(text)


def parse_args(argv: list[str] | None = None) -> argparse.Namespace:
    ap = _Parser(description=__doc__.splitlines()[0])
    ap.add_argument("--gait", type=Path, default=Path("gaits/acyclic_step.toml"),
                    help="walk scenario (TOML)")
    ap.add_argument("--step", type=_step, default=None,
                    help="which single support (1-based; default 5, or the gait's last)")
    ap.add_argument("--directions", type=_choices("--directions", tuple(DIRECTIONS)),
                    default=("+y", "+x"))
    ap.add_argument("--phases", type=_choices("--phases", PHASES), default=PHASES)
    ap.add_argument("--stabilizer", type=_choices("--stabilizer", tuple(STABILIZER)),
                    default=("on", "off"))
    ap.add_argument("--tolerance-n", type=_positive("--tolerance-n"), default=2.0)
    ap.add_argument("--max-force-n", type=_positive("--max-force-n"), default=400.0)
    ap.add_argument("--after-s", type=_positive("--after-s"), default=1.0,
                    help="simulate this long after the push ends [s]")
    ap.add_argument("--criterion", choices=CRITERIA, default="detector",
                    help="detector: the walk's fall detector (trunk tilt > 10°, a stance "
                         "sole sliding > 5 mm, a non-sole floor contact); topple: the same "
                         "without the stance-slip criterion, and the trunk back within "
                         f"{RECOVERED_TILT_DEG:g}° at the stop")
    ap.add_argument("--scan-n", type=_forces, default=None,
                    help="instead of the bisection, walk each of these forces [N] "
                         "(comma-separated): shows whether survival is monotone in F")
    ap.add_argument("--out", type=Path,
                    default=Path("runs") / f"push-recovery-{time.strftime('%Y%m%d-%H%M%S')}")
    args = ap.parse_args(argv)
    if args.max_force_n <= args.tolerance_n:
        ap.error(f"--max-force-n {args.max_force_n:g}: must exceed --tolerance-n "
                 f"{args.tolerance_n:g}")
    return args


# --- the study -------------------------------------------------------------------------

@dataclass(frozen=True)
class Window:
    """Where a push goes: its phase, the push's start [s] (simulation time, on the physics
    grid) and the stance foot of the single support it belongs to."""

    phase: str
    phase_name: str
    start_s: float
    stance_foot: str
    plan_sample: int
    """Plan sample at the push's middle."""


def push_windows(plan, settle_s: float, step: int | None, dt_s: float) -> dict[str, Window]:
    """The single support number ``step`` (1-based; ``None``: min(5, count)) of the plan's
    gait and the double support after it, each push centred on the phase's middle."""
    from rh2_sim.errors import ConfigError

    phases = plan.gait.phases
    singles = [i for i, p in enumerate(phases) if p.kind == "single_support"]
    if not singles:
        raise ConfigError("--gait: the gait has no single support to push in")
    n = min(5, len(singles)) if step is None else step
    if n > len(singles):
        raise ConfigError(f"--step {n}: the gait has {len(singles)} single support(s): "
                          f"1 .. {len(singles)}")
    i = singles[n - 1]
    after = phases[i + 1] if i + 1 < len(phases) else None
    if after is None or after.kind != "double_support":
        raise ConfigError(f"--step {n}: no double support after that single support")
    out = {}
    plan_dt = float(plan.time_s[1] - plan.time_s[0])
    for phase, p in (("single", phases[i]), ("double", after)):
        mid = settle_s + 0.5 * (p.start_s + p.stop_s)
        start = round((mid - 0.5 * PUSH_DURATION_S) / dt_s) * dt_s
        k = min(plan.n_samples - 1, round((mid - settle_s) / plan_dt))
        out[phase] = Window(phase, p.name, round(start, 9), phases[i].stance_foot, k)
    return out


def survives_walk(config, plan, window: Window, direction: str, force_n: float,
                  stop_s: float, criterion: str = "detector") -> dict:
    """One walk of ``config`` (its plan ``plan``) pushed by ``force_n`` [N] along
    ``direction`` in ``window``, stopped at ``stop_s``: the fall detector's verdict."""
    from rh2_sim.params.disturbances import Push
    from rh2_sim.walk import FallCriteria, WalkConfig, detect_fall, run_walk
    from rh2_sim.walk.phases import stance_masks

    pushes = ()
    if force_n > 0:
        force = tuple(force_n * c for c in DIRECTIONS[direction])
        pushes = (Push(body=PUSH_BODY, start_s=window.start_s, duration_s=PUSH_DURATION_S,
                       force_n=force),)
    cfg = WalkConfig(scenario=replace(config.scenario, disturbances=pushes),
                     controller=config.controller, stabilizer=config.stabilizer)
    t0 = time.perf_counter()
    result = run_walk(cfg, plan, stop_s=stop_s)
    wall = time.perf_counter() - t0
    stance = stance_masks(plan.gait, plan.phase[result.plan_index])
    criteria = FallCriteria() if criterion == "detector" else FallCriteria(
        max_stance_slip_m=math.inf)
    fall = detect_fall(result.time_s, result.bodies, stance, criteria)
    final_tilt_deg = float(np.degrees(result.bodies.trunk_tilt_rad[-1]))
    fell, message = verdict(fall.fell or result.diverged, fall.message(), final_tilt_deg,
                            float(result.time_s[-1]), criterion)
    return {"force_n": force_n, "impulse_n_s": force_n * PUSH_DURATION_S, "fell": fell,
            "diverged": result.diverged, "fall": message, "fall_time_s": fall.time_s,
            "max_trunk_tilt_deg": fall.max_trunk_tilt_deg, "final_trunk_tilt_deg": final_tilt_deg,
            "max_stance_slip_m": fall.max_stance_slip_m, "wall_time_s": wall,
            "result": result}


def bounds(result, plan, windows: dict[str, Window], directions) -> dict:
    """m, z_c, ω and, per direction, d and m·ω·d (the stance sole), plus the double
    support polygon's distance from the planned CoM."""
    model = result.legs.model
    mass = float(np.sum(model.body_mass))
    z_c = float(np.mean(plan.com_m[:, 2] - 0.5 * (plan.left_sole_m[:, 2]
                                                  + plan.right_sole_m[:, 2])))
    omega = math.sqrt(GRAVITY_M_S2 / z_c)
    foot = windows["single"].stance_foot
    geom, site = model.geom(f"{foot}_sole"), model.site(f"{foot}_sole")
    centre, half = (geom.pos - site.pos)[:2], geom.size[:2]
    out = {"mass_kg": mass, "com_height_m": z_c, "omega_per_s": omega, "stance_foot": foot,
           "sole_half_size_m": [float(h) for h in half],
           "sole_centre_from_frame_m": [float(c) for c in centre], "directions": {}}
    for name in directions:
        u = np.array(DIRECTIONS[name][:2])
        axis = int(np.argmax(np.abs(u)))
        d = float(half[axis] + np.sign(u[axis]) * centre[axis])
        w = windows["double"]
        poly = plan.support_polygon_m(w.plan_sample)
        d_poly = ray_to_polygon_edge_m(plan.com_m[w.plan_sample, :2], u, poly)
        out["directions"][name] = {
            "distance_m": d, "bound_n_s": capture_point_bound_n_s(mass, z_c, d),
            "double_support_distance_m": d_poly,
            "double_support_bound_n_s": capture_point_bound_n_s(mass, z_c, max(d_poly, 0.0))}
    return out


def is_monotone(verdicts: list[tuple[float, bool]]) -> bool:
    """Whether no force survived above a force that fell (``(force, survived)`` pairs)."""
    fallen = [f for f, ok in verdicts if not ok]
    return not fallen or all(f < min(fallen) for f, ok in verdicts if ok)


def _bound_line(bound: dict, gait: str) -> str:
    return (f"Gait `{gait}`; bound m·ω·d with m = {bound['mass_kg']:.2f} kg, "
            f"z_c = {bound['com_height_m']:.3f} m, ω = {bound['omega_per_s']:.3f} 1/s, "
            f"stance sole {bound['stance_foot']} (half length × width "
            f"{bound['sole_half_size_m'][0]:.3f} × {bound['sole_half_size_m'][1]:.3f} m).")


def scan_table(rows: list[dict], bound: dict, gait: str) -> str:
    """The ``--scan-n`` table: each force's verdict (S survived, F fell)."""
    forces = [f for f, _ in next((r["scan"] for r in rows if "scan" in r), [])]
    lines = [_bound_line(bound, gait), "",
             "| push | phase | stabilizer | " + " | ".join(f"{f:g} N" for f in forces)
             + " | monotone |", "|---|---|---|" + "---|" * (len(forces) + 1)]
    for r in rows:
        head = f"| {r['direction']} | {r['phase']} | {r['stabilizer']} | "
        if r["baseline_fell"]:
            lines.append(head + f"falls without a push: {r['baseline_fall']} |")
            continue
        lines.append(head + " | ".join("S" if ok else "F" for _, ok in r["scan"])
                     + f" | {'yes' if r['monotone'] else 'no'} |")
    return "\n".join(lines) + "\n"


def table(rows: list[dict], bound: dict, gait: str) -> str:
    lines = [_bound_line(bound, gait), "",
             "| push | phase | window [s] | stabilizer | largest survived [N] | impulse "
             "[N·s] | smallest fallen [N] | bound m·ω·d [N·s] (d [m]) | survived / bound "
             "| walks | first fall (smallest fallen) |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        b = bound["directions"][r["direction"]]
        d, cp = b["distance_m"], b["bound_n_s"]
        ref = f"{cp:.2f} ({d:.3f})"
        if r["phase"] == "double":
            ref += (f"; polygon {b['double_support_bound_n_s']:.2f} "
                    f"({b['double_support_distance_m']:.3f})")
        win = f"{r['push_start_s']:.3f}–{r['push_start_s'] + PUSH_DURATION_S:.3f}"
        if r["baseline_fell"]:
            lines.append(f"| {r['direction']} | {r['phase']} | {win} | {r['stabilizer']} | "
                         f"— (falls without a push: {r['baseline_fall']}) | | | {ref} | | 1 | |")
            continue
        surv, fell = r["survived_n"], r["fell_n"]
        lines.append(
            f"| {r['direction']} | {r['phase']} | {win} | {r['stabilizer']} | "
            f"{'≥ ' if fell is None else ''}{surv:.1f} | {surv * PUSH_DURATION_S:.2f} | "
            f"{'—' if fell is None else f'{fell:.1f}'} | {ref} | "
            f"{surv * PUSH_DURATION_S / cp:.2f} | {r['walks']} | {r['fall_at_fell_n'] or ''} |")
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    from rh2_sim.claims import release_all

    try:
        return _main(parse_args(argv), argv)
    finally:
        release_all()  # the --out claim, however the study ends


def _main(args: argparse.Namespace, argv: list[str] | None) -> int:
    from rh2_sim.errors import Rh2SimError
    from rh2_sim.planning import plan_gait
    from rh2_sim.planning.scenario_loader import load_scenario
    from rh2_sim.provenance import provenance
    from rh2_sim.run_directory import atomic_run_dir, check_destination
    from rh2_sim.walk import WalkConfig

    try:
        out = check_destination(args.out)
        scenario = load_scenario(args.gait)
        configs = {s: WalkConfig(scenario=scenario, stabilizer=STABILIZER[s])
                   for s in args.stabilizer}
        t0 = time.perf_counter()
        plan = plan_gait(scenario)
        plan_wall = time.perf_counter() - t0
        some = next(iter(configs.values()))
        windows = push_windows(plan, some.settle_s, args.step, some.physics_step_s)
    except Rh2SimError as exc:
        print(f"push_recovery.py: error: {exc}", file=sys.stderr)
        return 2
    print(f"planned {args.gait} in {plan_wall:.1f} s; pushes: "
          + "; ".join(f"{w.phase} ({w.phase_name}) {w.start_s:.3f}–"
                      f"{w.start_s + PUSH_DURATION_S:.3f} s" for w in windows.values()),
          flush=True)
    start = time.perf_counter()
    rows: list[dict] = []
    count = [0]
    bound = None
    for s in args.stabilizer:
        cfg = configs[s]
        for phase in args.phases:
            w = windows[phase]
            stop = w.start_s + PUSH_DURATION_S + args.after_s
            for direction in args.directions:
                evals: list[dict] = []

                def walk(force: float, cfg=cfg, w=w, direction=direction, stop=stop,
                         evals=evals, s=s, phase=phase) -> bool:
                    r = survives_walk(cfg, plan, w, direction, force, stop, args.criterion)
                    nonlocal bound
                    if bound is None:
                        bound = bounds(r["result"], plan, windows, args.directions)
                    del r["result"]
                    evals.append(r)
                    count[0] += 1
                    print(f"[{count[0]}] {direction} {phase} stabilizer {s} F = {force:.1f} N "
                          f"({force * PUSH_DURATION_S:.2f} N·s): "
                          f"{'FELL ' + r['fall'] if r['fell'] else 'survived'} "
                          f"[{r['wall_time_s']:.1f} s]", flush=True)
                    return not r["fell"]

                row = {"direction": direction, "phase": phase, "phase_name": w.phase_name,
                       "push_start_s": w.start_s, "stop_s": stop, "stabilizer": s}
                if not walk(0.0):
                    row.update(baseline_fell=True, baseline_fall=evals[0]["fall"],
                               survived_n=None, fell_n=0.0, walks=1, fall_at_fell_n=None,
                               evaluations=evals)
                    rows.append(row)
                    continue
                if args.scan_n is not None:
                    verdicts = [(f, walk(f)) for f in args.scan_n]
                    row.update(baseline_fell=False, scan=verdicts, walks=len(evals),
                               monotone=is_monotone(verdicts), evaluations=evals)
                    rows.append(row)
                    continue
                res = largest_survived(walk, args.max_force_n, args.tolerance_n)
                fell_eval = next((e for e in evals if e["force_n"] == res.fell_n), None)
                row.update(baseline_fell=False, survived_n=res.survived_n, fell_n=res.fell_n,
                           survived_impulse_n_s=res.survived_n * PUSH_DURATION_S,
                           walks=len(evals),
                           fall_at_fell_n=fell_eval["fall"] if fell_eval else None,
                           evaluations=evals)
                rows.append(row)
    wall = time.perf_counter() - start
    md = (scan_table if args.scan_n is not None else table)(rows, bound, str(args.gait))
    verdict = {"detector": "the fall detector (trunk tilt > 10°, stance slip > 5 mm, a "
                           "non-sole floor contact) or a divergence",
               "topple": "trunk tilt > 10°, a non-sole floor contact, a divergence or the "
                         f"trunk still tilted > {RECOVERED_TILT_DEG:g}° at the stop (stance "
                         "slip not counted)"}[args.criterion]
    md = (f"Push {PUSH_DURATION_S:g} s on the {PUSH_BODY}, centred on the phase's middle; "
          f"walk stopped {args.after_s:g} s after it; fell = {verdict}.\n\n{md}")
    command = "python scripts/push_recovery.py " + " ".join(
        sys.argv[1:] if argv is None else argv)
    summary = {"gait": str(args.gait), "command": command,
               "push": {"body": PUSH_BODY, "duration_s": PUSH_DURATION_S,
                        "after_s": args.after_s},
               "criterion": args.criterion, "tolerance_n": args.tolerance_n,
               "max_force_n": args.max_force_n,
               "windows": {k: vars(v) for k, v in windows.items()},
               "bound": bound, "rows": rows, "plan_wall_time_s": plan_wall,
               "walks": count[0], "wall_time_s": wall, "provenance": provenance()}
    with atomic_run_dir(out) as tmp:
        (tmp / "summary.json").write_text(json.dumps(summary, indent=2) + "\n", "utf-8")
        (tmp / "table.md").write_text(md, "utf-8")
    print(md)
    print(f"{count[0]} walks in {wall:.0f} s (plan {plan_wall:.1f} s) -> {out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
