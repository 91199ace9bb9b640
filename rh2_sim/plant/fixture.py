"""The paper's one-joint benchmark as a MuJoCo model: n_sim independent joints in one model.

Each copy is a fixed-base link of inertia J_l on a hinge, driven through
:func:`~rh2_sim.plant.drive.add_joint_drive`, with a load torque τ_l(t) applied by the
:class:`~rh2_sim.plant.plant.Plant` as the generalized force −τ_l on the link hinge (Eq. 7:
``J_l θ̈_l = τ_fl − τ_l``). The copies do not interact, so
stepping the model once steps every Monte Carlo sample; each can have its own parameters and
delays.
"""

from __future__ import annotations

from collections.abc import Sequence

import mujoco
import numpy as np

from rh2_sim.errors import ParameterError
from rh2_sim.params import ActuatorParams, BusParams, JointFixtureParams
from rh2_sim.params.thermal import ThermalConditions
from rh2_sim.params.validation import check_positive
from rh2_sim.physics_steps import BENCHMARK_PHYSICS_STEP_S
from rh2_sim.plant.drive import add_joint_drive
from rh2_sim.plant.plant import Plant

__all__ = ["build_fixture_spec", "build_fixture", "DEFAULT_PHYSICS_STEP_S", "INTEGRATORS"]

DEFAULT_PHYSICS_STEP_S = BENCHMARK_PHYSICS_STEP_S
"""The fixture's default step: the single-joint benchmark's
(:data:`rh2_sim.physics_steps.BENCHMARK_PHYSICS_STEP_S`, 0.1 ms)."""

INTEGRATORS = {"implicitfast": mujoco.mjtIntegrator.mjINT_IMPLICITFAST,
               "euler": mujoco.mjtIntegrator.mjINT_EULER}
"""MuJoCo integrators the fixture may use. ``implicitfast`` (default) treats every
velocity-dependent force implicitly; ``euler`` only the joint damping (MuJoCo's implicit
damping): cheaper (8 % of a Monte Carlo batch at 0.2 ms, 25 % at 0.1 ms) and as accurate
against a 0.05 ms implicitfast reference (``python scripts/bench.py --only mc_steps``)."""

_SPACING_M = 0.5


def _as_list(x, n: int, cls) -> list:
    if isinstance(x, cls):
        return [x] * n
    x = list(x)
    if len(x) != n:
        raise ValueError(f"expected {n} {cls.__name__} objects, got {len(x)}")
    return x


def build_fixture_spec(
    params: JointFixtureParams | Sequence[JointFixtureParams] = JointFixtureParams(),
    bus: BusParams | Sequence[BusParams] = BusParams(),
    *,
    n_sim: int | None = None,
    physics_step_s: float = DEFAULT_PHYSICS_STEP_S,
    design: ActuatorParams | None = None,
    closed_loop: bool = True,
    integrator: str = "implicitfast",
    thermal: ThermalConditions | None = None,
) -> tuple[mujoco.MjSpec, list]:
    """Build the spec of ``n_sim`` one-joint fixtures; returns ``(spec, drives)``.

    ``integrator``: a key of :data:`INTEGRATORS`. ``thermal``: the winding-temperature
    model's conditions (:func:`~rh2_sim.plant.drive.add_joint_drive`; default: off).
    """
    check_positive("physics_step_s", physics_step_s)
    if integrator not in INTEGRATORS:
        raise ParameterError("integrator", integrator, " or ".join(INTEGRATORS))
    if n_sim is None:
        n_sim = 1 if isinstance(params, JointFixtureParams) else len(params)
    plist = _as_list(params, n_sim, JointFixtureParams)
    blist = _as_list(bus, n_sim, BusParams)
    spec = mujoco.MjSpec()
    spec.modelname = "rh2_joint_fixture"
    spec.compiler.degree = False
    spec.option.timestep = physics_step_s
    spec.option.integrator = INTEGRATORS[integrator]
    # The only constraint rows are the rotors' Coulomb friction, one per fixture on its own
    # hinge, so the dual problem is diagonal: PGS solves it exactly in one sweep, the same
    # solution as Newton (to 1e-15, tests/plant) at 0.6x the cost of the step (a second
    # sweep, to see that nothing changed, would cost 0.3x more).
    spec.option.solver = mujoco.mjtSolver.mjSOL_PGS
    spec.option.iterations = 1
    spec.option.gravity = [0.0, 0.0, 0.0]
    drives = []
    for k, (p, b) in enumerate(zip(plist, blist, strict=True)):
        name = f"joint{k}"
        pos = (_SPACING_M * k, 0.0, 0.0)
        link = spec.worldbody.add_body(name=f"{name}_link", pos=pos)
        link.explicitinertial = True
        link.mass = 1.0
        link.ipos = [0.0, 0.0, 0.0]
        link.inertia = [p.link_inertia_kg_m2] * 3
        link.add_joint(name=name, type=mujoco.mjtJoint.mjJNT_HINGE, axis=[0.0, 0.0, 1.0])
        drives.append(add_joint_drive(spec, spec.worldbody, name, p.actuator, b, pos=pos,
                                      design=design, closed_loop=closed_loop,
                                      thermal=thermal))
    return spec, drives


def build_fixture(
    params: JointFixtureParams | Sequence[JointFixtureParams] = JointFixtureParams(),
    bus: BusParams | Sequence[BusParams] = BusParams(),
    **kwargs,
) -> Plant:
    """Compile :func:`build_fixture_spec` into a :class:`Plant` of shape ``(n_sim, 1)``."""
    spec, drives = build_fixture_spec(params, bus, **kwargs)
    n = len(drives)
    plist = _as_list(params, n, JointFixtureParams)
    model = spec.compile()
    ratio = np.array([[p.actuator.gear.ratio] for p in plist])
    return Plant(model, [[el] for el in drives], ratio)
