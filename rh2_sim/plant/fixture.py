"""The paper's one-joint benchmark as a MuJoCo model: n_sim independent joints in one model.

Each copy is a fixed-base link of inertia J_l on a hinge, driven through
:func:`~rh2_sim.plant.drive.add_joint_drive`, with a load torque τ_l(t) applied by a plain
motor actuator of gear −1 (Eq. 7: ``J_l θ̈_l = τ_fl − τ_l``). The copies do not interact, so
stepping the model once steps every Monte Carlo sample; each can have its own parameters and
delays.
"""

from __future__ import annotations

from collections.abc import Sequence

import mujoco
import numpy as np

from rh2_sim.params import ActuatorParams, BusParams, JointFixtureParams
from rh2_sim.params.validation import check_positive
from rh2_sim.plant.drive import add_joint_drive
from rh2_sim.plant.plant import Plant

__all__ = ["build_fixture_spec", "build_fixture", "DEFAULT_PHYSICS_STEP_S"]

DEFAULT_PHYSICS_STEP_S = 1e-4
"""0.1 ms: 24 steps per 2.4 ms cycle; well below the two-mass and inner-loop periods
(the current is integrated exactly by MuJoCo, so L/R = 0.27 ms does not limit it)."""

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
) -> tuple[mujoco.MjSpec, list]:
    """Build the spec of ``n_sim`` one-joint fixtures; returns ``(spec, drives)``."""
    check_positive("physics_step_s", physics_step_s)
    if n_sim is None:
        n_sim = 1 if isinstance(params, JointFixtureParams) else len(params)
    plist = _as_list(params, n_sim, JointFixtureParams)
    blist = _as_list(bus, n_sim, BusParams)
    spec = mujoco.MjSpec()
    spec.modelname = "rh2_joint_fixture"
    spec.compiler.degree = False
    spec.option.timestep = physics_step_s
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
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
        pos = [_SPACING_M * k, 0.0, 0.0]
        link = spec.worldbody.add_body(name=f"{name}_link", pos=pos)
        link.explicitinertial = True
        link.mass = 1.0
        link.ipos = [0.0, 0.0, 0.0]
        link.inertia = [p.link_inertia_kg_m2] * 3
        link.add_joint(name=name, type=mujoco.mjtJoint.mjJNT_HINGE, axis=[0.0, 0.0, 1.0])
        drives.append(add_joint_drive(spec, spec.worldbody, name, p.actuator, b, pos=pos,
                                      design=design, closed_loop=closed_loop))
        load = spec.add_actuator(name=f"{name}_load", trntype=mujoco.mjtTrn.mjTRN_JOINT,
                                 target=name)
        load.gear[0] = -1.0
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
    loads = np.array([[f"{el.joint}_load"] for el in drives], dtype=object)
    return Plant(model, [[el] for el in drives], ratio, load_actuators=loads)
