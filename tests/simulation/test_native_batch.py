"""The compiled per-member work of batched walks and the compiled body recorder
(rh2_sim.simulation.native_batch) give the Python paths' numbers, bit for bit.

Each comparison runs the same work twice, once with the compiled functions and once with
``native_batch.library`` returning ``None`` (the Python paths, as without a C compiler or
with ``RH2_SIM_NATIVE=0``), and compares with ``np.array_equal``.
"""

from __future__ import annotations

from dataclasses import fields, replace
from types import SimpleNamespace

import mujoco
import numpy as np
import pytest

from rh2_sim.params.disturbances import PlantErrors, Push
from rh2_sim.planning import load_scenario, plan_gait
from rh2_sim.simulation import native_batch
from rh2_sim.walk import WalkConfig, run_walk
from rh2_sim.walk.batch import run_walk_batch
from rh2_sim.walk.bodies import BodyRecorder
from rh2_sim.walk.falls import FallCriteria

STOP_S = 0.2
"""Simulated time of each walk here [s] (83 control ticks; the push acts from 0.1004 s to
0.1506 s)."""


def _python_paths(monkeypatch) -> None:
    monkeypatch.setattr(native_batch, "library", lambda: None)


def test_the_compiled_sum_is_numpys_add_reduce():
    """The contact forces' sums: numpy's pairwise summation, whatever the count (a sole
    with ≥ 8 contacts is summed in numpy's blocks of 8, not left to right)."""
    lib = native_batch.library()
    assert lib is not None  # built where this suite runs
    rng = np.random.default_rng(5)
    sizes = [*range(0, 40), 127, 128, 129, 255, 256, 300, 1031]
    for n in sizes:
        for _ in range(4):
            a = rng.standard_normal(n) * 10.0 ** rng.integers(-6, 6, n)
            assert lib.add_reduce(a) == np.add.reduce(a), n
    # left to right would differ from numpy's grouping on these
    a = np.array([1.0, 1e-16, 1e-16, 1e-16, 1e-16, 1e-16, 1e-16, 1e-16, 1e-16])
    assert lib.add_reduce(a) == np.add.reduce(a) != sum(a.tolist())


_DROPPED = """
<mujoco>
  <option timestep="0.002" cone="elliptic"/>
  <worldbody>
    <geom name="floor" type="plane" size="2 2 0.1" contype="0" conaffinity="1"/>
    <body name="trunk" pos="0 0 0.27" euler="0 14 0">
      <freejoint/>
      <geom type="box" size="0.1 0.15 0.05" mass="5" contype="0" conaffinity="0"/>
      <body name="left_foot" pos="0 0.1 -0.2">
        <geom name="left_sole" type="box" size="0.09 0.05 0.01" mass="0.5" contype="1"
              conaffinity="0"/>
        <site name="left_sole" pos="0 0 -0.01"/>
      </body>
      <body name="right_foot" pos="0 -0.1 -0.2">
        <geom name="right_sole" type="box" size="0.09 0.05 0.01" mass="0.5" contype="1"
              conaffinity="0"/>
        <site name="right_sole" pos="0 0 -0.01"/>
      </body>
      <body name="knee" pos="{knee_x_m} 0 -0.12">
        <geom name="knee" type="sphere" size="0.03" mass="{knee_kg}" contype="1"
              conaffinity="0"/>
      </body>
    </body>
    <body name="tiles">
      {tiles}
    </body>
  </worldbody>
</mujoco>
"""


def _dropped_model(knee_x_m: float, knee_kg: float) -> mujoco.MjModel:
    """A trunk with two soles and a knee dropped tilted onto a floor with tiles (their top
    faces level with the floor; geoms of a later body than the soles, so a sole is the
    first geom of its contacts with them, and they count as the sole's, as the floor's
    do). A light knee near the trunk: the soles settle with up to 12 contacts each; a
    heavy one ahead: the trunk tips and the knee (a foreign body) lands."""
    tiles = "\n".join(
        f'<geom name="tile{i}{j}" type="box" pos="{x} {y} -0.05" size="0.03 0.03 0.05" '
        f'contype="0" conaffinity="1"/>'
        for i, x in enumerate((-0.04, 0.02, 0.08)) for j, y in enumerate((-0.1, 0.1)))
    return mujoco.MjModel.from_xml_string(_DROPPED.format(tiles=tiles, knee_x_m=knee_x_m,
                                                          knee_kg=knee_kg))


def _record_both(model: mujoco.MjModel, monkeypatch, n_tick: int = 300):
    """Both recorders' recordings of one simulation, and per tick the most contacts on one
    sole and the contacts' geom pairs."""
    data = mujoco.MjData(model)
    stepper = SimpleNamespace(plant=SimpleNamespace(model=model, data=data))
    compiled = BodyRecorder()
    compiled.start(n_tick, stepper)
    with monkeypatch.context() as m:
        _python_paths(m)
        python = BodyRecorder()
        python.start(n_tick, stepper)
    assert compiled._native is not None and python._native is None
    mujoco.mj_forward(model, data)
    floor, soles = model.geom("floor").id, [model.geom(f"{s}_sole").id for s in ("left", "right")]
    most, sets = 0, set()
    for k in range(n_tick):
        compiled.record(k, stepper)
        python.record(k, stepper)
        if data.ncon:
            geom = data.contact.geom
            other = np.where(geom[:, 0] == floor, geom[:, 1], geom[:, 0])
            most = max(most, *(int((other == g).sum()) for g in soles))
            sets.add(geom.tobytes())
        mujoco.mj_step(model, data, 4)
    return compiled.result(), python.result(), most, sets


def test_the_compiled_body_recorder_is_the_python_one_on_contacts(monkeypatch):
    """One simulation recorded by both recorders at every tick: soles with many contacts,
    contact sets changing, a foreign body landing."""
    most_contacts, knee_landed = 0, False
    for knee_x_m, knee_kg in ((0.2, 0.3), (0.25, 4.0)):
        model = _dropped_model(knee_x_m, knee_kg)
        a, b, most, sets = _record_both(model, monkeypatch)
        for name, value in b.arrays().items():
            assert np.array_equal(a.arrays()[name], value), name
        assert len(sets) >= 3  # the contacts change: classified anew
        assert (b.left_normal_force_n > 0).any() and (b.right_normal_force_n > 0).any()
        assert b.trunk_tilt_rad.max() > 0.2
        most_contacts = max(most_contacts, most)
        knee_landed |= bool((b.foreign_contact_body == model.body("knee").id).any())
    assert most_contacts >= 8 and knee_landed


@pytest.fixture(scope="module")
def plan_and_configs():
    sc = load_scenario("gaits/acyclic_step.toml")
    plan = plan_gait(sc)
    push = Push(body="trunk", start_s=0.1004, duration_s=0.0502, force_n=(0.0, 60.0, 0.0))
    scenarios = [
        sc,
        replace(sc, bus=replace(sc.bus, sensor_delay_s=0.0016, actuator_delay_s=0.0048,
                                encoder_noise_rad=7e-5),
                plant=PlantErrors(payload_kg=2.0, payload_offset_m=(0.02, 0.0, 0.05),
                                  floor_friction=0.8, stiffness_scale=0.9,
                                  friction_scale=1.2)),
        replace(sc, disturbances=(push,), plant=PlantErrors(payload_kg=1.0,
                                                            friction_scale=0.8)),
        replace(sc, bus=replace(sc.bus, sensor_delay_s=0.0, actuator_delay_s=0.004)),
    ]
    configs = [WalkConfig(scenario=s, noise_seed=3 + i) for i, s in enumerate(scenarios)]
    return plan, configs


def _arrays(result) -> dict[str, np.ndarray]:
    out = {f"joints.{f.name}": getattr(result.joints, f.name) for f in fields(result.joints)}
    out.update({f"bodies.{k}": v for k, v in result.bodies.arrays().items()})
    out.update({f"sensors.{k}": v for k, v in result.sensors.arrays().items()})
    d = result.legs.plant.data
    out.update({"qpos": d.qpos, "qvel": d.qvel, "act": d.act, "ctrl": d.ctrl,
                "diverged": np.array(result.diverged)})
    return out


def _assert_equal(a, b) -> None:
    x, y = _arrays(a), _arrays(b)
    assert x.keys() == y.keys()
    for name in x:
        assert x[name].shape == y[name].shape, name
        assert np.array_equal(x[name], y[name], equal_nan=x[name].dtype.kind == "f"), name


def test_a_compiled_batch_is_the_python_batch_and_each_walk_alone(plan_and_configs,
                                                                   monkeypatch):
    plan, configs = plan_and_configs
    compiled = run_walk_batch(configs, plan, threads=2, stop_s=STOP_S)
    with monkeypatch.context() as m:
        _python_paths(m)
        python = run_walk_batch(configs, plan, threads=2, stop_s=STOP_S)
    for a, b in zip(compiled, python, strict=True):
        assert a.joints.time_s.size == 83
        _assert_equal(a, b)
    for config, got in zip(configs, compiled, strict=True):
        _assert_equal(run_walk(config, plan, stop_s=STOP_S), got)
    # the push moved its walk (the pushed members' path was exercised)
    unpushed = replace(configs[2], scenario=replace(configs[2].scenario, disturbances=()))
    assert not np.array_equal(run_walk(unpushed, plan, stop_s=STOP_S).bodies.com_m,
                              compiled[2].bodies.com_m)


def test_stopped_walks_are_the_same_compiled_or_not(plan_and_configs, monkeypatch):
    """Walks stopped after a fall keep the same last state and controls (the compiled path
    writes a tick's controls in the stepping threads, a stopped walk's in ``stop``)."""
    plan, configs = plan_and_configs
    criteria = FallCriteria(max_trunk_tilt_rad=0.0035)
    compiled = run_walk_batch(configs, plan, threads=2, stop_s=STOP_S, criteria=criteria)
    with monkeypatch.context() as m:
        _python_paths(m)
        python = run_walk_batch(configs, plan, threads=2, stop_s=STOP_S, criteria=criteria)
    sizes = [r.joints.time_s.size for r in compiled]
    assert 1 < min(sizes) and len(set(sizes)) > 1  # stopped at different ticks
    for a, b in zip(compiled, python, strict=True):
        _assert_equal(a, b)


class _CountingLibrary:
    """The compiled library, its batch calls counted: (members, physics steps, controls
    written) per call."""

    def __init__(self, lib: native_batch.Library):
        self.lib, self.mj_step, self.bodies_record = lib, lib.mj_step, lib.bodies_record
        self.calls: list[tuple[int, int, bool]] = []

    def advance(self, step, members, index, n, cyc, tick, triplets, n_member):
        self.calls.append((n, cyc, triplets is not None))
        self.lib.advance(step, members, index, n, cyc, tick, triplets, n_member)


def test_the_batch_uses_the_compiled_path_and_records_in_its_threads(plan_and_configs,
                                                                     monkeypatch):
    """Not a vacuous comparison: every member's period went through the C calls (the pushed
    one's gather too), with its controls, and the stepping threads recorded the bodies
    (each recorder's own call to the C recorder was for tick 0 only)."""
    plan, configs = plan_and_configs
    counting = _CountingLibrary(native_batch.library())
    own_calls = []
    native_struct = BodyRecorder._native_struct

    def spy_struct(self, n_tick):
        out = native_struct(self, n_tick)
        record = self._record_c
        self._record_c = lambda ref, k: (own_calls.append(k), record(ref, k))
        return out

    monkeypatch.setattr(native_batch, "library", lambda: counting)
    monkeypatch.setattr(BodyRecorder, "_native_struct", spy_struct)
    results = run_walk_batch(configs[:3], plan, threads=2, stop_s=0.12)
    n_tick = results[0].joints.time_s.size
    assert n_tick == 50 and all(r.bodies.com_m.shape == (50, 3) for r in results)
    stepped = [(n, written) for n, cyc, written in counting.calls if cyc > 0]
    pushed = [n for n, cyc, _ in counting.calls if cyc == 0]  # stepped by the push schedule
    # advanced after every tick (the last one's state is the walk's final state)
    assert sum(n for n, _ in stepped) + sum(pushed) == 3 * n_tick
    assert all(written for n, written in stepped if n)  # the controls written in C
    assert pushed  # the push (from 0.1004 s, inside a period) too
    assert own_calls == [0, 0, 0]
