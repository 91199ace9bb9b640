"""Per-tick cost of the default walk's closed loop, by part (microseconds per tick).

    python scripts/walk_tick_profile.py [--repeats 5] [--frozen] [--controller ipid]

Wraps the loop's parts (the stepper's send and advance, the controller, the reference, the
noise, the plant's command and readings, each recorder) with ``time.perf_counter`` and
runs the default walk (``gaits/acyclic_step.toml``); prints, for the fastest of the
repeats, each part's microseconds per tick. Indented parts are inside ``send`` or
``advance``. A wrapper costs ≈ 0.1 µs, so small parts read high. ``--frozen`` makes
``Plant.step`` a no-op (the robot stays at its initial state, contacts included): the
loop's Python alone, much less sensitive to the machine's load than the closed loop (the
physics is then ≈ 0). Not a test: the numbers depend on the machine.
"""

from __future__ import annotations

import argparse
import collections
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _parts():
    import rh2_sim.bus as bus
    import rh2_sim.control.grouped as grouped
    import rh2_sim.plant.plant as plant
    import rh2_sim.simulation.recorders as recorders
    import rh2_sim.simulation.stepper as stepper
    import rh2_sim.walk.bodies as bodies
    import rh2_sim.walk.reference as reference
    import rh2_sim.walk.sensors as sensors

    return (
        (stepper.ClosedLoopStepper, "send", "send"),
        (stepper.ClosedLoopStepper, "advance", "advance"),
        (plant.Plant, "step", "  advance: MuJoCo (Plant.step)"),
        (grouped.GroupedController, "step", "  send: controller"),
        (grouped.GroupedController, "step_into", "  send: controller"),  # the compiled tick
        (reference.PlanReference, "__call__", "  send: reference (2 instants)"),
        (bus.EncoderNoise, "__call__", "  send: encoder noise"),
        (plant.Plant, "encoder", "  send: encoder reading"),
        (plant.Plant, "set_command", "  send: set_command"),
        (bus.CommandBuffer, "push", "  send: command buffer push"),
        (bus.CommandBuffer, "in_effect", "  send: command in effect"),
        (recorders.JointRecorder, "record", "joint recorder"),
        (bodies.BodyRecorder, "record", "body recorder"),
        (sensors.SensorRecorder, "record", "sensor recorder"),
    )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--frozen", action="store_true", help="Plant.step a no-op")
    ap.add_argument("--controller", default="ipid")
    args = ap.parse_args()
    from rh2_sim.planning import load_scenario, plan_gait
    from rh2_sim.plant.plant import Plant
    from rh2_sim.walk import WalkConfig, run_walk

    spent: dict[str, float] = collections.defaultdict(float)
    clock = time.perf_counter

    def wrap(cls, name, label):
        f = getattr(cls, name)

        def timed(*a, **k):
            t0 = clock()
            try:
                return f(*a, **k)
            finally:
                spent[label] += clock() - t0
        setattr(cls, name, timed)

    parts = _parts()
    if args.frozen:
        Plant.step = lambda self, n_steps=1: None
        parts = tuple(p for p in parts if (p[0], p[1]) != (Plant, "step"))
    for cls, name, label in parts:
        wrap(cls, name, label)
    scenario = load_scenario(ROOT / "gaits" / "acyclic_step.toml")
    plan = plan_gait(scenario)
    config = WalkConfig(scenario=scenario, controller=args.controller)
    best = None
    for _ in range(args.repeats):
        spent.clear()
        result = run_walk(config, plan)
        n = result.time_s.size
        row = {k: v / n * 1e6 for k, v in spent.items()}
        row["closed loop"] = result.wall_time_s / n * 1e6
        if best is None or row["closed loop"] < best["closed loop"]:
            best = row
    assert best is not None
    rest = best["closed loop"] - sum(v for k, v in best.items()
                                     if not k.startswith(" ") and k != "closed loop")
    print(f"{args.controller}, {'physics frozen, ' if args.frozen else ''}fastest of "
          f"{args.repeats}: µs per tick")
    for label in dict.fromkeys(("closed loop", *(p[2] for p in parts))):  # once each
        if label in best:
            print(f"{best[label]:9.1f}  {label}")
    print(f"{rest:9.1f}  loop body and the rest")


if __name__ == "__main__":
    main()
