"""The default MuJoCo physics step of each use [s], each defined once here.

Standard library only, so the command-line help can quote them without importing MuJoCo.
A step must divide the control cycle and the bus delays of the runs that use it
(:func:`rh2_sim.plant.delay_steps`); their convergence tables are in docs/performance.md.
"""

from __future__ import annotations

__all__ = ["WALK_PHYSICS_STEP_S", "BENCHMARK_PHYSICS_STEP_S", "MC_PHYSICS_STEP_S"]

WALK_PHYSICS_STEP_S = 2e-4
"""The walk's step, 0.2 ms (implicitfast), also the step written into the generated robot
model files: 0.2 and 0.4 ms agree (docs/paper-readings.md §16) and 0.2 ms resolves the
motors' electrical time constant L/R ≈ 0.27 ms."""

BENCHMARK_PHYSICS_STEP_S = 1e-4
"""The single-joint benchmark's step (the joint fixture's default, Table 1), 0.1 ms: 24 steps
per 2.4 ms cycle, well below the two-mass and inner-loop periods (MuJoCo integrates the
current exactly, so L/R = 0.27 ms does not limit it)."""

MC_PHYSICS_STEP_S = 2e-4
"""The Monte Carlo study's step, 0.2 ms (with MuJoCo's Euler integrator), twice the
benchmark's, chosen for throughput (convergence table on J_tot: docs/performance.md)."""
